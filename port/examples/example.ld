/* The example firmware's memory map: port/target/cm.ld's, with the RAM of
   a mid-size Cortex-M4 part, 64 KB (mps2-an386, which QEMU emulates, has
   4 MB there). The frame buffer (19,200 B), the workspace and the stack
   live in it; the part (the template) and the code in flash. */
MEMORY { FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 256K
         RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 64K }
ENTRY(Reset_Handler)
SECTIONS {
  .text : { KEEP(*(.vectors)) *(.text .text.*) *(.rodata .rodata.*) . = ALIGN(4); } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
  __etext_data = .;
  .data : AT(__etext_data) { __data_start = .; *(.data .data.*) . = ALIGN(4); __data_end = .; } > RAM
  .bss (NOLOAD) : { __bss_start = .; *(.bss .bss.* COMMON) . = ALIGN(4); __bss_end = .; } > RAM
  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
}
