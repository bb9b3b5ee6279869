// Instructions per evaluation on the board: the paper case's cached
// evaluation at its truth (85x69 footprint), and the pyramid scan's row of
// SSDs (ssd_sweep) at the paper case's coarse footprints; timed with SysTick under
// QEMU's -icount shift=0, where one instruction takes 1 ns of virtual time
// and SysTick ticks at 25 MHz (mps2-an386's system clock): instructions =
// ticks * 40.
#include <stdint.h>

#include "../../include/evoreg.h"
#include "../../lib/registration.h"
#include "../../lib/ssd.h"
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

volatile int64_t sink;
uint32_t sums[64];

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
    evoreg_q16::Registration reg(scene, tmpl, cfg);
    if (reg.carve(g, workspace, sizeof workspace, false) != EVOREG_OK) return 2;
    sink = reg.evaluate(109, 117, evoreg_q16::real(0.5)).error.raw;  // fill the cache

    *syst_rvr = 0xFFFFFF;
    *syst_cvr = 0;
    *syst_csr = 5;  // enable, processor clock
    constexpr int kRuns = 20;
    const uint32_t t0 = ticks();
    for (int k = 0; k < kRuns; ++k) sink = reg.evaluate(109, 117, evoreg_q16::real(0.5)).error.raw;
    const uint32_t t1 = ticks();
    const int64_t instructions = int64_t((t0 - t1) & 0xFFFFFF) * 40 / kRuns;
    runner_write("cortex-m4 (mps2-an386, qemu -icount shift=0): ");
    runner::write_int(instructions);
    runner_write(" instructions per cached evaluation, 85x69 footprint = ");
    runner::write_int(instructions * 100 / (85 * 69));
    runner_write("/100 per pixel\n");
    // The paper case's scans at level 2 (9x8 at 56 positions a row, 12x10
    // at 53) and level 3 (7x6 at 26).
    const int32_t sweeps[][3] = {{9, 8, 56}, {12, 10, 53}, {7, 6, 26}};
    for (const auto &c : sweeps) {
        const uint32_t s0 = ticks();
        for (int k = 0; k < kRuns; ++k)
            evoreg_q16::ssd_sweep(scene_pixels + 40 * kScene + 3, kScene, tmpl_pixels, c[0], c[1], c[2], sums);
        const uint32_t s1 = ticks();
        sink = sums[0];
        const int64_t n = int64_t((s0 - s1) & 0xFFFFFF) * 40 / kRuns;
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
    return 0;
}
