// The cost of a whole registration with the default method (auto), on
// Cortex-M4 under QEMU and on the host, from one source:
//  - the paper case: the real one, tests/data/astronaut.png's 256x256
//    scene (decoded on the host by paper_scene.c and included here as
//    bytes in flash), the 85x69 region at (109, 117) upscaled to 170x138,
//    the paper's protocol (x, y in [0, 255], s in [0.2, 1.5], budget 1000,
//    no pixel budget), 4 cache slots: a 234 KB workspace, in mps2-an386's
//    PSRAM (section .big);
//  - the same paper case in a 16 KB workspace (config's workspace_limit,
//    the buffer in PSRAM too, as this board has 16 KB of SRAM in all):
//    the same result, bit for bit, at its cost;
//  - the paper case with its template through a tone curve (another
//    picture's), the zero-mean objective (cfg.objective ZNCC), in the
//    default workspace and in 16 KB + the state + its prefix rows
//    (EVOREG_ZNCC_BYTES): again the same result, bit for bit;
//  - a QQVGA frame: the example firmware's case (../examples/frame.h), a
//    160x120 frame and the 40x30 part in flash, s in [0.5, 2], 2 cache
//    slots, 16 pyramid candidates (the example's), the other settings
//    config_init's;
//  - the QQVGA frame with its part turned (issue 20's rotation): the same
//    bench, distractors and noise, the part at the same place and scale
//    turned 37 degrees clockwise, registered with cfg.angle_min, angle_max
//    -180, 180 (auto's turned search, then its polish in four dimensions),
//    and the part turned 6 degrees, registered with -10, 10 (the unturned
//    search's places, then the turned polish); the scene drawn in integers
//    by the rotation convention (doc/spec.md), the same bytes on every
//    build; the QQVGA case's settings besides. Their lines add the angle
//    and the score, and the check is the centre and scale within 1 px of
//    the truth (evoreg_distance) and the angle within 1 degree.
// Each case prints one line of results, which the host build prints too
// (`make port-test` and `make port-bench` compare them), and on the board
// its instructions (QEMU -icount shift=0: one instruction per ns; SysTick at 25 MHz, so 40
// instructions a tick, its wraps counted by its interrupt) and its peak
// stack (the stack painted before the call). The host's instruction count
// comes from callgrind over evoreg_q16_register (`make port-bench`): the
// host binary takes the case's name. Built with -mcpu=cortex-m0 against the
// M0's library, the same cases run the Thumb-1 code on the same board (its
// lines say "cortex-m0 code"); `make port-test` diffs both boards' result
// lines against the host's.

// The static workspaces' sizes: the header's static-linking section.
#define EVOREG_STATIC_LINKING_ONLY

#include <stddef.h>
#include <stdint.h>

#include "../../include/evoreg.h"
#include "../examples/frame.h"
#include "../runner.h"

#ifndef EVOREG_PAPER_SCENE
#error "define EVOREG_PAPER_SCENE: the path of the paper scene's raw bytes"
#endif

// The scene's 65,536 bytes, in read-only data (flash on the board).
asm(".section .rodata.paper_scene,\"a\"\n"
    ".balign 4\n"
    ".global paper_scene\n"
    "paper_scene:\n"
    ".incbin \"" EVOREG_PAPER_SCENE "\"\n"
    ".global paper_scene_end\n"
    "paper_scene_end:\n"
    ".previous\n");
extern "C" const uint8_t paper_scene[], paper_scene_end[];

#if defined(__arm__)
#define BIG __attribute__((section(".big")))
#else
#define BIG
#endif

namespace {

constexpr int32_t kPaper = 256, kPaperTmplW = 170, kPaperTmplH = 138;
BIG uint8_t paper_tmpl[kPaperTmplW * kPaperTmplH];
BIG alignas(16) uint8_t paper_workspace[300000];

// 16 KB for the search, besides the registration's own state (which before
// issue 18 was on the stack): the same plan on the board and on the host.
// The zero-mean objective's case takes its prefix rows besides.
BIG alignas(16) uint8_t small_workspace[16384 + EVOREG_STATE_BYTES + EVOREG_ZNCC_BYTES(256)];

BIG uint8_t frame[FRAME_W * FRAME_H];
// Sized at compile time by the header's macros: the cache at s_max = 2
// (footprint 80x60) and the pyramid with 16 candidates.
BIG alignas(16) uint8_t frame_workspace[EVOREG_WORKSPACE_SIZE(
    EVOREG_CACHE_BYTES(80, 60, 2), EVOREG_PYRAMID_BYTES(FRAME_W, FRAME_H, PART_W, PART_H, 80, 60, 16))];
// The turned cases': the same plus rotation's, the turned footprint at
// s_max and auto's turned search (the header's sum).
BIG alignas(16) uint8_t turned_workspace[EVOREG_WORKSPACE_SIZE(
    EVOREG_CACHE_BYTES(80, 60, 2),
    EVOREG_PYRAMID_BYTES(FRAME_W, FRAME_H, PART_W, PART_H, 80, 60, 16) +
        EVOREG_TURNED_BYTES(80, 60) + EVOREG_TURNED_SEARCH_BYTES(FRAME_W, 80, 60))];

#if defined(__arm__)
volatile uint32_t *const syst_csr = reinterpret_cast<volatile uint32_t *>(0xE000E010);
volatile uint32_t *const syst_rvr = reinterpret_cast<volatile uint32_t *>(0xE000E014);
volatile uint32_t *const syst_cvr = reinterpret_cast<volatile uint32_t *>(0xE000E018);
volatile uint32_t wraps = 0;

uint64_t ticks() {
    uint32_t w, v;
    do {
        w = wraps;
        v = *syst_cvr;
    } while (w != wraps);
    return (uint64_t(w) << 24) + (0xFFFFFFu - v);
}

void start_clock() {
    *syst_rvr = 0xFFFFFF;
    *syst_cvr = 0;
    *syst_csr = 7;  // enable, its interrupt, the processor clock
    while (*syst_cvr == 0) {
    }  // reloaded: counting down from 0xFFFFFF
}

extern "C" uint32_t __bss_end;
extern "C" uint32_t stack_high_water(void);

// Paints the free stack again (as the reset handler does), so that the
// next stack_high_water() is this call's.
__attribute__((noinline)) void repaint_stack() {
    const uintptr_t sp = reinterpret_cast<uintptr_t>(__builtin_frame_address(0)) - 64;
    for (uint32_t *p = &__bss_end; reinterpret_cast<uintptr_t>(p) < sp;) *p++ = 0xA5A5A5A5u;
}
#endif

void write_line(const char *name, evoreg_status st, const evoreg_result &r, bool turned) {
    runner_write(name);
    if (st != EVOREG_OK) {
        runner_write(": FAILED, ");
        runner_write(evoreg_status_string(st));
        runner_write("\n");
        return;
    }
    runner_write(": pose ");
    runner::write_int(r.pose.x);
    runner_write(" ");
    runner::write_int(r.pose.y);
    runner_write(" ");
    runner::write_int(r.pose.s);
    if (turned) {
        runner_write(" angle ");
        runner::write_int(r.angle);
    }
    runner_write(" (Q16.16) error ");
    runner::write_int(r.error);
    runner_write(" evaluations ");
    runner::write_int(r.evaluations);
    runner_write(" pixels ");
    runner::write_int(static_cast<int64_t>(r.pixel_comparisons));
    if (turned) {
        runner_write(" score ");
        runner::write_int(r.score);
    }
    runner_write(" reliable ");
    runner::write_int(r.reliable);
    runner_write("\n");
}

// Registers and reports; on the board, the instructions and the peak stack.
// A turned case (an angle range) is checked on its angle too.
evoreg_status run_case(const char *name, const evoreg_image &scene, const evoreg_image &tmpl,
                       const evoreg_config &cfg, void *ws, size_t ws_size, const evoreg_pose &truth,
                       evoreg_real truth_angle = 0) {
    const bool turned = cfg.angle_min != 0 || cfg.angle_max != 0;
    size_t need = 0;
    evoreg_status st = evoreg_workspace_size(&cfg, scene.width, scene.height, tmpl.width, tmpl.height, &need);
    if (st == EVOREG_OK && need > ws_size) st = EVOREG_ERR_WORKSPACE;
    evoreg_result r;
#if defined(__arm__)
    repaint_stack();
    const uint64_t t0 = ticks();
#endif
    if (st == EVOREG_OK) st = evoreg_register(&scene, &tmpl, &cfg, ws, need, &r);
#if defined(__arm__)
    const uint64_t t1 = ticks();
    const uint32_t stack = stack_high_water();
#endif
    write_line(name, st, r, turned);
    if (st != EVOREG_OK) return st;
    evoreg_real d = 0;
    evoreg_distance(tmpl.width, tmpl.height, r.pose, truth, &d);
    runner_write("  workspace ");
    runner::write_int(static_cast<int64_t>(need));
    runner_write(" bytes; distance to the truth ");
    runner::write_int(d * 100 / 65536);
    runner_write("/100 px");
    const evoreg_real off = r.angle > truth_angle ? r.angle - truth_angle : truth_angle - r.angle;
    if (turned) {
        runner_write(", angle off by ");
        runner::write_int(int64_t(off) * 100 / 65536);
        runner_write("/100 degree");
    }
    runner_write("\n");
#if defined(__arm__)
#if defined(__ARM_ARCH_6M__)
    runner_write("  cortex-m0 code (on the M4 board): ");
#else
    runner_write("  cortex-m4: ");
#endif
    runner::write_int(static_cast<int64_t>((t1 - t0) * 40));
    runner_write(" instructions, peak stack ");
    runner::write_int(stack);
    runner_write(" bytes\n");
#endif
    return d < EVOREG_REAL(1.0) && off < EVOREG_REAL(1.0) ? EVOREG_OK : EVOREG_ERR_INTERNAL;
}

// The lowmem case's limit (the host may take another from its command line).
size_t small_limit = 16384 + EVOREG_STATE_BYTES;

// The template from another picture, for the zero-mean objective: the paper
// case's template through a tone curve and a contrast and brightness change
// (integers: the same bytes on every build), 40 + 0.7 t^2 / 255.
void tone_curve(uint8_t *t, size_t n) {
    for (size_t i = 0; i < n; ++i) t[i] = uint8_t(40 + uint32_t(t[i]) * t[i] * 7 / (255 * 10));
}

evoreg_status paper_case(bool small, bool zncc) {
    if (paper_scene_end - paper_scene != kPaper * kPaper) return EVOREG_ERR_IMAGE_SIZE;
    const evoreg_image scene = {paper_scene, kPaper, kPaper, kPaper};
    const evoreg_image region = {paper_scene + 117 * kPaper + 109, 85, 69, kPaper};
    evoreg_status st = evoreg_resample(&region, paper_tmpl, kPaperTmplW, kPaperTmplH, kPaperTmplW);
    if (st != EVOREG_OK) return st;
    if (zncc) tone_curve(paper_tmpl, sizeof paper_tmpl);
    const evoreg_image tmpl = {paper_tmpl, kPaperTmplW, kPaperTmplH, kPaperTmplW};
    evoreg_config cfg;
    st = evoreg_config_init(&cfg, kPaper, kPaper, kPaperTmplW, kPaperTmplH);
    if (st != EVOREG_OK) return st;
    cfg.x_min = 0, cfg.x_max = kPaper - 1, cfg.y_min = 0, cfg.y_max = kPaper - 1;
    cfg.s_min = EVOREG_REAL(0.2), cfg.s_max = EVOREG_REAL(1.5);
    cfg.budget = 1000;
    cfg.pixel_budget = 0;
    const evoreg_pose truth = {109, 117, EVOREG_REAL(0.5)};
    // The paper's objective, but for the tone-curve case.
    cfg.objective = zncc ? EVOREG_OBJECTIVE_ZNCC : EVOREG_OBJECTIVE_SSD;
    if (!small)
        return run_case(zncc ? "zncc paper case, tone curve, auto" : "paper case, auto", scene, tmpl,
                        cfg, paper_workspace, sizeof paper_workspace, truth);
    const size_t limit = small_limit + (zncc ? EVOREG_ZNCC_BYTES(kPaper) : 0);
    cfg.workspace_limit = limit;
    const bool fits = limit <= sizeof small_workspace;
    return run_case(zncc ? "zncc lowmem paper case, tone curve, auto, 16 KB + state + rows"
                         : "lowmem paper case, auto, 16 KB + state",
                    scene, tmpl, cfg, fits ? small_workspace : paper_workspace,
                    fits ? sizeof small_workspace : sizeof paper_workspace, truth);
}

evoreg_status qqvga_case() {
    if (frame_fill(frame) != 0) return EVOREG_ERR_INTERNAL;
    const evoreg_image scene = {frame, FRAME_W, FRAME_H, FRAME_W};
    const evoreg_image tmpl = {part_pixels, PART_W, PART_H, PART_W};
    evoreg_config cfg;
    const evoreg_status st = evoreg_config_init(&cfg, FRAME_W, FRAME_H, PART_W, PART_H);
    if (st != EVOREG_OK) return st;
    cfg.s_min = EVOREG_REAL(0.5), cfg.s_max = EVOREG_REAL(2.0);
    cfg.cache_slots = 2;
    cfg.objective = EVOREG_OBJECTIVE_SSD;  // the example's (find_part.c)
    cfg.pyramid.candidates = EVOREG_MAX_CANDIDATES;  // the example's (find_part.c)
    return run_case("qqvga frame, auto", scene, tmpl, cfg, frame_workspace, sizeof frame_workspace,
                    evoreg_pose{PART_TRUE_X, PART_TRUE_Y, PART_TRUE_S});
}

// The QQVGA frame with the part turned: frame.h's bench, distractors and
// sensor noise (frame_fill() draws its part unturned, so they are repeated
// here), and the part at the example's place and scale (footprint 52x39 at
// (87, 38)) turned by the angle of cosine c and sine s (Q14), by the
// rotation convention (evoreg_turned_pose, doc/spec.md): the scene pixel at
// offset (i, j) from the corner is D = (2i + 1 - fw, 2j + 1 - fh) half
// pixels from the footprint's centre, at U = c Dx + s Dy, V = -s Dx + c Dy
// in the unturned footprint, and belongs when -fw <= U < fw and
// -fh <= V < fh; it takes the part's bilinear sample there (the resampling
// rule: template x = (U + fw) W / (2 fw) - 1/2, clamped at the edges; 8
// fraction bits). Integers only: the same bytes on every build.
evoreg_status turned_frame_fill(uint8_t *f, int32_t c, int32_t s) {
    int32_t fw = 0, fh = 0;
    const evoreg_status st = evoreg_footprint(PART_W, PART_H, PART_TRUE_S, &fw, &fh);
    if (st != EVOREG_OK) return st;
    for (int32_t y = 0; y < FRAME_H; ++y)
        for (int32_t x = 0; x < FRAME_W; ++x) {
            const int32_t dx = x - 80, dy = y - 60;
            int32_t v = 70 + x / 3 + y / 4 - (dx * dx + dy * dy) / 256;
            if (x >= 12 && x < 44 && y >= 72 && y < 104)
                v = (x == 12 || x == 43 || y == 72 || y == 103) ? 90 : 48;
            if ((x - 36) * (x - 36) + (y - 34) * (y - 34) < 15 * 15) v = 205;
            const int32_t r2 = (x - 132) * (x - 132) + (y - 96) * (y - 96);
            if (r2 < 14 * 14 && r2 >= 10 * 10) v = 165;
            f[y * FRAME_W + x] = uint8_t(v < 0 ? 0 : (v > 255 ? 255 : v));
        }
    constexpr int64_t q = 16384;  // Q14
    for (int32_t y = 0; y < FRAME_H; ++y)
        for (int32_t x = 0; x < FRAME_W; ++x) {
            const int64_t dx = 2 * (x - PART_TRUE_X) + 1 - fw, dy = 2 * (y - PART_TRUE_Y) + 1 - fh;
            const int64_t u = c * dx + s * dy, v = -s * dx + c * dy;
            if (u < -fw * q || u >= fw * q || v < -fh * q || v >= fh * q) continue;
            // The template's place, 8 fraction bits: (U + fw) W / (2 fw) - 1/2.
            int64_t tx = (u + fw * q) * PART_W * 256 / (2 * fw * q) - 128;
            int64_t ty = (v + fh * q) * PART_H * 256 / (2 * fh * q) - 128;
            tx = tx < 0 ? 0 : (tx > (PART_W - 1) * 256 ? (PART_W - 1) * 256 : tx);
            ty = ty < 0 ? 0 : (ty > (PART_H - 1) * 256 ? (PART_H - 1) * 256 : ty);
            const int32_t x0 = int32_t(tx >> 8), y0 = int32_t(ty >> 8);
            const int32_t fx = int32_t(tx & 255), fy = int32_t(ty & 255);
            const int32_t x1 = x0 + (x0 < PART_W - 1), y1 = y0 + (y0 < PART_H - 1);
            const uint8_t *p = part_pixels;
            const int32_t top = p[y0 * PART_W + x0] * (256 - fx) + p[y0 * PART_W + x1] * fx;
            const int32_t bottom = p[y1 * PART_W + x0] * (256 - fx) + p[y1 * PART_W + x1] * fx;
            f[y * FRAME_W + x] = uint8_t((top * (256 - fy) + bottom * fy + 32768) >> 16);
        }
    for (int32_t y = 0; y < FRAME_H; ++y)  // frame.h's sensor noise
        for (int32_t x = 0; x < FRAME_W; ++x) {
            const uint32_t h = (uint32_t(x) * 73856093u) ^ (uint32_t(y) * 19349663u) ^ 0x5bd1e995u;
            const int32_t v = f[y * FRAME_W + x] + int32_t((h >> 11) % 11u) - 5;
            f[y * FRAME_W + x] = uint8_t(v < 0 ? 0 : (v > 255 ? 255 : v));
        }
    return EVOREG_OK;
}

// The turned part registered with an angle range: any turn (the part turned
// 37 degrees) or within 10 degrees (turned 6).
evoreg_status turned_case(bool any) {
    // cos, sin of 37 and 6 degrees in Q14 (the truth's angle is theirs:
    // atan2(9860, 13085) = 36.9993, atan2(1713, 16294) = 6.0015 degrees).
    evoreg_status st = any ? turned_frame_fill(frame, 13085, 9860)
                           : turned_frame_fill(frame, 16294, 1713);
    if (st != EVOREG_OK) return st;
    const evoreg_image scene = {frame, FRAME_W, FRAME_H, FRAME_W};
    const evoreg_image tmpl = {part_pixels, PART_W, PART_H, PART_W};
    evoreg_config cfg;
    st = evoreg_config_init(&cfg, FRAME_W, FRAME_H, PART_W, PART_H);
    if (st != EVOREG_OK) return st;
    cfg.s_min = EVOREG_REAL(0.5), cfg.s_max = EVOREG_REAL(2.0);
    cfg.cache_slots = 2;
    cfg.objective = EVOREG_OBJECTIVE_SSD;
    cfg.pyramid.candidates = EVOREG_MAX_CANDIDATES;
    cfg.angle_min = any ? EVOREG_REAL(-180) : EVOREG_REAL(-10);
    cfg.angle_max = any ? EVOREG_REAL(180) : EVOREG_REAL(10);
    return run_case(any ? "turned qqvga frame, 37 degrees, auto, angles -180..180"
                        : "small-turn qqvga frame, 6 degrees, auto, angles -10..10",
                    scene, tmpl, cfg, turned_workspace, sizeof turned_workspace,
                    evoreg_pose{PART_TRUE_X, PART_TRUE_Y, PART_TRUE_S},
                    any ? EVOREG_REAL(36.9993) : EVOREG_REAL(6.0015));
}

bool same(const char *a, const char *b) {
    while (*a != '\0' && *a == *b) ++a, ++b;
    return *a == *b;
}

}  // namespace

#if defined(__arm__)
extern "C" void SysTick_Handler(void) { wraps = wraps + 1; }
#endif

// On the host: the case named by the first argument ("paper", "lowmem",
// "zncc", "znccmem", "qqvga", "turned" or "small-turn"), or every one.
int main(int argc, char **argv) {
#if defined(__arm__)
    start_clock();
    // The clock's own check: a loop of a known 3 instructions an iteration.
    const uint64_t c0 = ticks();
    uint32_t n = 1000000;
    // (GCC passes Thumb-1 inline asm as divided syntax: the M0 build's.)
    asm volatile(".syntax unified\n1: subs %0, %0, #1\n nop\n bne 1b" : "+r"(n) : : "cc");
    const uint64_t c1 = ticks();
    runner_write("clock check: a 3,000,000-instruction loop measures ");
    runner::write_int(static_cast<int64_t>((c1 - c0) * 40));
    runner_write(" instructions\n");
#endif
    const char *only = argc > 1 && argv != nullptr ? argv[1] : "";
    // "lowmem BYTES": the paper case within another limit (the README's table).
    if (argc > 2 && argv != nullptr) {
        small_limit = 0;
        for (const char *p = argv[2]; *p >= '0' && *p <= '9'; ++p) small_limit = small_limit * 10 + size_t(*p - '0');
    }
    int failed = 0;
    if (only[0] == '\0' || same(only, "paper")) failed += paper_case(false, false) != EVOREG_OK;
    if (only[0] == '\0' || same(only, "lowmem")) failed += paper_case(true, false) != EVOREG_OK;
    if (only[0] == '\0' || same(only, "zncc")) failed += paper_case(false, true) != EVOREG_OK;
    if (only[0] == '\0' || same(only, "znccmem")) failed += paper_case(true, true) != EVOREG_OK;
    if (only[0] == '\0' || same(only, "qqvga")) failed += qqvga_case() != EVOREG_OK;
    if (only[0] == '\0' || same(only, "turned")) failed += turned_case(true) != EVOREG_OK;
    if (only[0] == '\0' || same(only, "small-turn")) failed += turned_case(false) != EVOREG_OK;
    return failed;
}
