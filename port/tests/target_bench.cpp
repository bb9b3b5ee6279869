// Instructions per evaluation on the board: the paper case's cached
// evaluation at its truth (85x69 footprint), the pyramid scan's row of
// SSDs (ssd_sweep) at the paper case's coarse footprints, the resampler per
// output pixel (whole footprints as the cache fills them, and rows as a
// streamed footprint takes them) and the pyramid's 2x2 halving per output
// pixel; timed with SysTick under QEMU's -icount shift=0, where one
// instruction takes 1 ns of virtual time and SysTick ticks at 25 MHz
// (mps2-an386's system clock): instructions = ticks * 40. `make port-bench`
// builds it for Cortex-M4; built with -mcpu=cortex-m0 (and the M0 library)
// it runs the Thumb-1 code on the same board, the M0's figures.
#include <stdint.h>

#include "../../include/evoreg.h"
#include "../../lib/kernels/box_filter.h"
#include "../../lib/registration/registration.h"
#include "../../lib/kernels/resample.h"
#include "../../lib/kernels/ssd.h"
#include "../runner.h"

namespace {

constexpr int32_t kScene = 256, kTmplW = 170, kTmplH = 138;
__attribute__((section(".big"))) uint8_t scene_pixels[kScene * kScene];
__attribute__((section(".big"))) uint8_t tmpl_pixels[kTmplW * kTmplH];
__attribute__((section(".big"))) alignas(16) uint8_t workspace[300000];

volatile uint32_t *const syst_csr = reinterpret_cast<volatile uint32_t *>(0xE000E010);
volatile uint32_t *const syst_rvr = reinterpret_cast<volatile uint32_t *>(0xE000E014);
volatile uint32_t *const syst_cvr = reinterpret_cast<volatile uint32_t *>(0xE000E018);

uint32_t ticks() { return *syst_cvr; }  // counts down, 24 bits

// Instructions per call of body(), over `runs` calls: SysTick's ticks, 40
// instructions each.
template <typename Body>
int64_t instructions_per_run(int runs, const Body &body) {
    const uint32_t t0 = ticks();
    for (int k = 0; k < runs; ++k) body();
    const uint32_t t1 = ticks();
    return int64_t((t0 - t1) & 0xFFFFFF) * 40 / runs;
}

volatile int64_t sink;
uint32_t sums[64];
__attribute__((section(".big"))) uint8_t out_pixels[kScene * kScene];
__attribute__((section(".big"))) evoreg_q16::Tap tap_room[kScene];

// ": N instructions, N/100 per output pixel", after the case's name.
void report(int64_t instructions, int64_t pixels) {
    runner_write(": ");
    runner::write_int(instructions);
    runner_write(" instructions, ");
    runner::write_int(instructions * 100 / pixels);
    runner_write("/100 per output pixel\n");
}

// One size of whole resample (a cache fill): src_w x src_h of the scene to
// dst_w x dst_h.
void bench_resample(int32_t src_w, int32_t src_h, int32_t dst_w, int32_t dst_h) {
    const evoreg_q16::ImageView src = {scene_pixels + 3 * kScene + 1, src_w, src_h, kScene};
    const int64_t n = instructions_per_run(
        4, [&] { evoreg_q16::resample(src, out_pixels, dst_w, dst_h, size_t(dst_w)); });
    sink = out_pixels[dst_w * dst_h - 1];
    runner_write("  resample ");
    runner::write_int(src_w);
    runner_write("x");
    runner::write_int(src_h);
    runner_write(" -> ");
    runner::write_int(dst_w);
    runner_write("x");
    runner::write_int(dst_h);
    report(n, int64_t(dst_w) * dst_h);
}

// A streamed footprint's rows (resample_taps, the column taps made once):
// every row of src_w x src_h to dst_w x dst_h.
void bench_rows(int32_t src_w, int32_t src_h, int32_t dst_w, int32_t dst_h) {
    evoreg_q16::ColumnTaps taps;
    taps.set_room(tap_room);
    const evoreg_q16::Tap *cols = taps.get(src_w, dst_w);
    const int64_t n = instructions_per_run(4, [&] {
        evoreg_q16::AxisTaps rows(src_h, dst_h);
        for (int32_t j = 0; j < dst_h; ++j) {
            const evoreg_q16::Tap ty = rows.next();
            const uint8_t *r0 = scene_pixels + (3 + ty.i0) * kScene + 1;
            evoreg_q16::resample_taps(r0, r0 + kScene, ty, cols, dst_w, out_pixels + j * dst_w);
        }
    });
    sink = out_pixels[dst_w * dst_h - 1];
    runner_write("  resample_taps rows ");
    runner::write_int(src_w);
    runner_write(" -> ");
    runner::write_int(dst_w);
    runner_write(", ");
    runner::write_int(dst_h);
    runner_write(" rows");
    report(n, int64_t(dst_w) * dst_h);
}

// The pyramid's 2x2 means of a w x h view of the scene.
void bench_halve(int32_t w, int32_t h) {
    const evoreg_q16::ImageView src = {scene_pixels + 1, w, h, kScene};
    const int64_t n = instructions_per_run(4, [&] { evoreg_q16::box_halve(src, out_pixels); });
    sink = out_pixels[0];
    runner_write("  box_halve ");
    runner::write_int(w);
    runner_write("x");
    runner::write_int(h);
    report(n, int64_t(w / 2) * (h / 2));
}

}  // namespace

int main(int, char **) {
    for (int32_t y = 0; y < kScene; ++y)
        for (int32_t x = 0; x < kScene; ++x)
            scene_pixels[y * kScene + x] = static_cast<uint8_t>((x * 7 + y * 3 + ((x * y) >> 5)) & 0xFF);
    const evoreg_image region = {scene_pixels + 117 * kScene + 109, 85, 69, kScene};
    evoreg_resample(&region, tmpl_pixels, kTmplW, kTmplH, kTmplW);
    const evoreg_image scene = {scene_pixels, kScene, kScene, kScene};
    const evoreg_image tmpl = {tmpl_pixels, kTmplW, kTmplH, kTmplW};
    evoreg_config cfg;
    evoreg_config_init(&cfg, kScene, kScene, kTmplW, kTmplH);
    cfg.s_min = EVOREG_REAL(0.2), cfg.s_max = EVOREG_REAL(1.5);
    evoreg_q16::Geometry g;
    evoreg_q16::check_config(&cfg, kScene, kScene, kTmplW, kTmplH, &g);
    evoreg_q16::Registration *placed = nullptr;
    if (evoreg_q16::Registration::place(scene, tmpl, cfg, g, workspace, sizeof workspace, false,
                                        &placed) != EVOREG_OK)
        return 2;
    evoreg_q16::Registration &reg = *placed;
    sink = reg.evaluate(109, 117, evoreg_q16::real(0.5)).error.raw;  // fill the cache

    *syst_rvr = 0xFFFFFF;
    *syst_cvr = 0;
    *syst_csr = 5;  // enable, processor clock
    constexpr int kRuns = 20;
    const int64_t instructions = instructions_per_run(
        kRuns, [&] { sink = reg.evaluate(109, 117, evoreg_q16::real(0.5)).error.raw; });
#if defined(__ARM_FEATURE_DSP)
    runner_write("cortex-m4 (mps2-an386, qemu -icount shift=0): ");
#else
    runner_write("thumb-1 code, cortex-m0 build (on mps2-an386, qemu -icount shift=0): ");
#endif
    runner::write_int(instructions);
    runner_write(" instructions per cached evaluation, 85x69 footprint = ");
    runner::write_int(instructions * 100 / (85 * 69));
    runner_write("/100 per pixel\n");
    // The paper case's scans at level 2 (9x8 at 56 positions a row, 12x10
    // at 53) and level 3 (7x6 at 26).
    const int32_t sweeps[][3] = {{9, 8, 56}, {12, 10, 53}, {7, 6, 26}};
    for (const auto &c : sweeps) {
        const int64_t n = instructions_per_run(kRuns, [&] {
            evoreg_q16::ssd_sweep(scene_pixels + 40 * kScene + 3, kScene, tmpl_pixels, c[0], c[1], c[2], sums);
        });
        sink = sums[0];
        runner_write("  ssd_sweep ");
        runner::write_int(c[0]);
        runner_write("x");
        runner::write_int(c[1]);
        runner_write(" at ");
        runner::write_int(c[2]);
        runner_write(" positions: ");
        runner::write_int(n);
        runner_write(" instructions, ");
        runner::write_int(n * 100 / (c[0] * c[1] * c[2]));
        runner_write("/100 per footprint pixel\n");
    }
    // The paper case's resamples: the full template to its truth's
    // footprint (2:1), a template level to a footprint a little smaller
    // (85x69 -> 74x60, 42x34 -> 22x17), an upscale (the QQVGA part at 1.3),
    // the smallest footprint from the full template (5:1); its streamed
    // rows (the 16 KB run); the pyramid's halvings (odd sizes too).
    bench_resample(170, 138, 85, 69);
    bench_resample(85, 69, 74, 60);
    bench_resample(42, 34, 22, 17);
    bench_resample(40, 30, 52, 39);
    bench_resample(170, 138, 35, 28);
    bench_rows(170, 138, 85, 69);
    bench_rows(170, 138, 35, 28);
    bench_halve(256, 256);
    bench_halve(85, 69);
    bench_halve(21, 17);
    return 0;
}
