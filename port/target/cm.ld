/* One memory map for the boards QEMU emulates (qemu-system-arm -M mps2-an386
   and -M microbit; port/README.md): mps2-an386 (Cortex-M4) and microbit
   (Cortex-M0, the smallest: 16 KB of RAM), both with flash at 0 and SRAM at
   0x20000000, so one script serves both. BIG is
   mps2's PSRAM, used only by the M4 benchmark for the paper case's images
   (section .big); the tests leave it empty. */
MEMORY { FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 256K
         RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 16K
         BIG  (rw)  : ORIGIN = 0x21000000, LENGTH = 4M }
ENTRY(Reset_Handler)
SECTIONS {
  .text : { KEEP(*(.vectors)) *(.text .text.*) *(.rodata .rodata.*) . = ALIGN(4); } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
  __etext_data = .;
  .data : AT(__etext_data) { __data_start = .; *(.data .data.*) . = ALIGN(4); __data_end = .; } > RAM
  .bss (NOLOAD) : { __bss_start = .; *(.bss .bss.* COMMON) . = ALIGN(4); __bss_end = .; } > RAM
  .big (NOLOAD) : { *(.big .big.*) } > BIG
  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
}
