// The fixed-point library on target: a 64x64 scene and a 24x20 template,
// synthesised in code, registered by every method; pose, error and
// evaluation count must equal the values the host's fixed build produced
// (stored below), so x86-64, Cortex-M4 and Cortex-M0 agree bit for bit.
// Also: the workspace macros equal the function, and a workspace one
// alignment short fails cleanly; and the SSD kernel (the assembly loops on
// target) gives the objective's exact error at every row alignment (below,
// ssd_at_every_alignment), and so does the pyramid scan's row of SSDs
// (sweep_at_every_alignment). Runs on the host too (make test), where
// `target_tests --print` prints the table of expected values.
#include <stddef.h>
#include <stdint.h>

#include "../../include/evoreg.h"
#include "../../lib/ssd.h"
#include "../runner.h"

namespace {

constexpr int32_t kSceneW = 64, kSceneH = 64, kTmplW = 24, kTmplH = 20;
constexpr int32_t kTruthX = 30, kTruthY = 25;  // region 12x10, upscaled by 2

uint8_t scene_pixels[kSceneW * kSceneH];
uint8_t tmpl_pixels[kTmplW * kTmplH];

// Smooth blobs plus a little hash noise: structure at the coarse scale for
// the pre-processing and texture at the fine one. Integer arithmetic only.
void synthesise() {
    static const int32_t blobs[][4] = {
        // centre x, centre y, radius, amplitude
        {12, 14, 11, 90}, {40, 30, 9, -70}, {34, 28, 5, 60}, {52, 50, 13, 80}, {20, 48, 8, -60},
    };
    for (int32_t y = 0; y < kSceneH; ++y)
        for (int32_t x = 0; x < kSceneW; ++x) {
            int32_t v = 110 + x + y / 2;
            for (const auto &b : blobs) {
                const int32_t dx = x - b[0], dy = y - b[1], r2 = b[2] * b[2];
                const int32_t d2 = dx * dx + dy * dy;
                if (d2 < r2) v += b[3] * (r2 - d2) / r2;
            }
            const uint32_t h = (static_cast<uint32_t>(x) * 73856093u) ^ (static_cast<uint32_t>(y) * 19349663u);
            v += static_cast<int32_t>((h >> 7) % 17) - 8;
            scene_pixels[y * kSceneW + x] = static_cast<uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
        }
    const evoreg_image region = {scene_pixels + kTruthY * kSceneW + kTruthX, 12, 10, kSceneW};
    evoreg_resample(&region, tmpl_pixels, kTmplW, kTmplH, kTmplW);
}

const evoreg_image scene = {scene_pixels, kSceneW, kSceneH, kSceneW};
const evoreg_image tmpl = {tmpl_pixels, kTmplW, kTmplH, kTmplW};

constexpr uint32_t kSlots = 2;
constexpr uint32_t kBudget = 300;

// The largest method scratch: the pyramid and a population, or the
// simplex's grid at factor 1.
constexpr size_t kPyramidScratch =
    EVOREG_PYRAMID_BYTES(kSceneW, kSceneH, kTmplW, kTmplH, kTmplW, kTmplH, 4) + EVOREG_POPULATION_BYTES(30);
constexpr size_t kGridScratch = EVOREG_PREPROCESS_BYTES(kSceneW, kSceneH, kTmplW, kTmplH, 1);
// The exhaustive's window (below): +-4 px around the truth, footprints up to
// 0.6 of the template.
constexpr int32_t kWindow = 4;
constexpr size_t kExhaustiveScratch =
    EVOREG_EXHAUSTIVE_BYTES(EVOREG_EXHAUSTIVE_COVER(kSceneW, kTruthX - kWindow, kTruthX + kWindow, kTmplW),
                            EVOREG_EXHAUSTIVE_COVER(kSceneH, kTruthY - kWindow, kTruthY + kWindow, kTmplH));
constexpr size_t kMax2(size_t a, size_t b) { return a > b ? a : b; }
alignas(16) uint8_t workspace[EVOREG_WORKSPACE_SIZE(
    EVOREG_CACHE_BYTES(kTmplW, kTmplH, kSlots),
    kMax2(kExhaustiveScratch, kMax2(kPyramidScratch, kGridScratch)))];

// The paper's pre-processing (the simplex's grid, none for the others)
// unless `pyramid`.
evoreg_config config_for(evoreg_method method, bool pyramid = false) {
    evoreg_config c;
    evoreg_config_init(&c, kSceneW, kSceneH, kTmplW, kTmplH);
    c.method = method;
    c.preprocess = pyramid ? EVOREG_PREPROCESS_PYRAMID
                           : (method == EVOREG_METHOD_SIMPLEX ? EVOREG_PREPROCESS_GRID : EVOREG_PREPROCESS_NONE);
    c.x_min = 0, c.x_max = kSceneW - 1, c.y_min = 0, c.y_max = kSceneH - 1;
    c.s_min = EVOREG_REAL(0.3), c.s_max = EVOREG_REAL(1.0);
    c.budget = kBudget;
    if (!pyramid) c.pixel_budget = 0;  // the paper's runs: evaluations only
    c.seed = 7;
    c.cache_slots = kSlots;
    evoreg_swarm_set_preset(&c.swarm, EVOREG_SWARM_CONSTRICTION);
    if (method == EVOREG_METHOD_EXHAUSTIVE) {
        c.x_min = kTruthX - kWindow, c.x_max = kTruthX + kWindow;
        c.y_min = kTruthY - kWindow, c.y_max = kTruthY + kWindow;
        c.s_min = EVOREG_REAL(0.4), c.s_max = EVOREG_REAL(0.6);
        c.scale_step = EVOREG_REAL(0.05);
        c.budget = 100000;
    }
    return c;
}

struct Expected {
    evoreg_method method;
    bool pyramid;
    int32_t x, y;
    evoreg_real s;
    evoreg_error error;
    uint32_t evaluations;
};

// Produced by the host's fixed build: `build/fixed/port/target_tests --print`.
const Expected expected[] = {
    {EVOREG_METHOD_EXHAUSTIVE, false, 30, 25, 32768, 352802, 1},
    {EVOREG_METHOD_SIMPLEX, false, 30, 25, 33777, 352802, 115},
    {EVOREG_METHOD_ANNEALING, false, 32, 26, 25554, 6313301, 300},
    {EVOREG_METHOD_GENETIC, false, 11, 40, 24965, 39468146, 243},
    {EVOREG_METHOD_SWARM, false, 30, 25, 31166, 3070659, 300},
    {EVOREG_METHOD_AUTO, true, 30, 25, 32768, 352802, 300},
    {EVOREG_METHOD_SIMPLEX, true, 30, 25, 32768, 352802, 300},
    {EVOREG_METHOD_ANNEALING, true, 30, 25, 32768, 352802, 300},
    {EVOREG_METHOD_GENETIC, true, 30, 25, 32768, 352802, 300},
    {EVOREG_METHOD_SWARM, true, 30, 25, 32768, 352802, 300},
};

bool print_table = false;

void registers_like_the_host() {
    if (print_table) runner_write("--- expected values ---\n");
    for (const Expected &e : expected) {
        const evoreg_config c = config_for(e.method, e.pyramid);
        evoreg_result r;
        const evoreg_status st = evoreg_register(&scene, &tmpl, &c, workspace, sizeof workspace, &r);
        CHECK_EQ(st, EVOREG_OK);
        if (st != EVOREG_OK) continue;
        CHECK_EQ(r.saturated, 0);
        if (print_table) {
            runner_write("    {");
            runner_write(evoreg_method_name(e.method));
            runner_write(e.pyramid ? ", true, " : ", false, ");
            runner::write_int(r.pose.x);
            runner_write(", ");
            runner::write_int(r.pose.y);
            runner_write(", ");
            runner::write_int(r.pose.s);
            runner_write(", ");
            runner::write_int(r.error);
            runner_write(", ");
            runner::write_int(r.evaluations);
            runner_write("},\n");
            continue;
        }
        CHECK_EQ(r.pose.x, e.x);
        CHECK_EQ(r.pose.y, e.y);
        CHECK_EQ(r.pose.s, e.s);
        CHECK_EQ(r.error, e.error);
        CHECK_EQ(r.evaluations, e.evaluations);
    }
}

// The simplex finds the truth: the case is a fair one.
void simplex_finds_truth() {
    const evoreg_config c = config_for(EVOREG_METHOD_SIMPLEX);
    evoreg_result r;
    CHECK_EQ(evoreg_register(&scene, &tmpl, &c, workspace, sizeof workspace, &r), EVOREG_OK);
    const evoreg_pose truth = {kTruthX, kTruthY, EVOREG_REAL(0.5)};
    evoreg_real d = EVOREG_REAL(99.0);
    CHECK_EQ(evoreg_distance(kTmplW, kTmplH, r.pose, truth, &d), EVOREG_OK);
    CHECK(d < EVOREG_REAL(1.0));
}

void workspace_macros_match_function() {
    for (int pyramid = 0; pyramid < 2; ++pyramid)
    for (int m = 0; m < EVOREG_METHOD_COUNT_; ++m) {
        const evoreg_config c = config_for(static_cast<evoreg_method>(m), pyramid != 0);
        int32_t fw = 0, fh = 0;
        CHECK_EQ(evoreg_footprint(kTmplW, kTmplH, c.s_max, &fw, &fh), EVOREG_OK);
        size_t scratch = 0;
        if (m == EVOREG_METHOD_SIMPLEX && !pyramid)
            scratch = EVOREG_PREPROCESS_BYTES(kSceneW, kSceneH, kTmplW, kTmplH, c.simplex.preprocess_factor);
        if ((pyramid && m != EVOREG_METHOD_EXHAUSTIVE) || m == EVOREG_METHOD_AUTO)
            scratch = EVOREG_PYRAMID_BYTES(kSceneW, kSceneH, kTmplW, kTmplH, fw, fh, c.pyramid.candidates);
        if (m == EVOREG_METHOD_GENETIC) scratch += EVOREG_POPULATION_BYTES(kBudget / 10);
        if (m == EVOREG_METHOD_SWARM) scratch += EVOREG_POPULATION_BYTES(c.swarm.size);
        if (m == EVOREG_METHOD_EXHAUSTIVE)
            scratch = EVOREG_EXHAUSTIVE_BYTES(EVOREG_EXHAUSTIVE_COVER(kSceneW, c.x_min, c.x_max, fw),
                                              EVOREG_EXHAUSTIVE_COVER(kSceneH, c.y_min, c.y_max, fh));
        size_t n = 0;
        CHECK_EQ(evoreg_workspace_size(&c, kSceneW, kSceneH, kTmplW, kTmplH, &n), EVOREG_OK);
        CHECK_EQ(n, EVOREG_WORKSPACE_SIZE(EVOREG_CACHE_BYTES(fw, fh, c.cache_slots), scratch));
        CHECK(n <= sizeof workspace);
    }
}

void too_small_workspace_fails() {
    for (int m = 0; m < EVOREG_METHOD_COUNT_; ++m) {
        const evoreg_config c = config_for(static_cast<evoreg_method>(m));
        size_t n = 0;
        evoreg_workspace_size(&c, kSceneW, kSceneH, kTmplW, kTmplH, &n);
        CHECK(n <= sizeof workspace);
        if (n > sizeof workspace) continue;  // never past the buffer
        evoreg_result r;
        r.evaluations = 12345;
        // 16 bytes short fails at any alignment; nothing is written.
        CHECK_EQ(evoreg_register(&scene, &tmpl, &c, workspace, n - 16, &r), EVOREG_ERR_WORKSPACE);
        CHECK_EQ(r.evaluations, 12345u);
        CHECK_EQ(evoreg_register(&scene, &tmpl, &c, workspace, n, &r), EVOREG_OK);
    }
}

// The SSD kernel at every alignment (lib/ssd.cpp's assembly on target: the
// Thumb-2 DSP loop on M4, the Thumb-1 loop on M0; the plain loop on the
// host), through evoreg_evaluate(): the scene's pixels start at offsets
// 0..3 with strides of every residue mod 4, so its rows start at every
// phase and step through the phases every way; the footprint is 1..64 wide
// (and 20, 52, 64 wide resampled), its rows in the cache at every phase
// through its width and the clipped poses (left, right, top, bottom,
// corners, one pixel wide, wholly outside). Each error must equal the
// objective's formula (evoreg.h) computed here byte by byte, in the fixed
// build's formats: round(ssd * 2^16 / n_in) + penalty.raw * n_out in Q47.16,
// with the footprint resampled by evoreg_resample(), the objective's rule.
// No memory of its own (the M0 board's stack has about 200 bytes to spare):
// its images and workspace are carved from `workspace`, which the other
// tests leave free between calls.
constexpr int32_t kAlignSceneW = 64, kAlignSceneH = 12, kAlignTmplMaxW = 64, kAlignTmplMaxH = 6;
constexpr size_t kAlignEvalBytes = EVOREG_WORKSPACE_SIZE(EVOREG_CACHE_BYTES(64, 8, 1), 0);
constexpr size_t kAlignRefBytes = 64 * 8;  // the footprint at its largest, 64x8
constexpr size_t kAlignTmplBytes = size_t(kAlignTmplMaxW) * kAlignTmplMaxH;
constexpr size_t kAlignSceneBytes = 3 + size_t(kAlignSceneH) * (kAlignSceneW + 3);
constexpr size_t kAlignRound(size_t n) { return (n + 15) & ~size_t(15); }
static_assert(kAlignRound(kAlignEvalBytes) + kAlignRound(kAlignRefBytes) + kAlignRound(kAlignTmplBytes) +
                  kAlignSceneBytes <= sizeof workspace,
              "the alignment test's buffers fit the workspace");

struct AlignBuffers {
    uint8_t *eval, *ref, *tmpl, *scene;
};
AlignBuffers align_buffers() {
    AlignBuffers b;
    b.eval = workspace;
    b.ref = b.eval + kAlignRound(kAlignEvalBytes);
    b.tmpl = b.ref + kAlignRound(kAlignRefBytes);
    b.scene = b.tmpl + kAlignRound(kAlignTmplBytes);
    return b;
}

uint32_t align_rng = 12345;
// Bytes with both extremes common, so that |a - b| reaches 255 either way.
uint8_t align_byte() {
    align_rng = align_rng * 1664525u + 1013904223u;
    const uint32_t r = align_rng >> 16;
    switch (r & 7u) {
    case 0: return 0;
    case 1: return 255;
    default: return static_cast<uint8_t>(r >> 3);
    }
}

uint32_t align_cases = 0, align_failures = 0;

// One footprint size: the template tw x th at scale s against the scene
// views of every offset and stride residue, at the poses below.
void align_case(const AlignBuffers &buf, int32_t tw, int32_t th, evoreg_real s) {
    const evoreg_image t = {buf.tmpl, tw, th, size_t(tw)};
    int32_t fw = 0, fh = 0;
    CHECK_EQ(evoreg_footprint(tw, th, s, &fw, &fh), EVOREG_OK);
    CHECK(size_t(fw) * size_t(fh) <= kAlignRefBytes);
    if (size_t(fw) * size_t(fh) > kAlignRefBytes) return;
    CHECK_EQ(evoreg_resample(&t, buf.ref, fw, fh, size_t(fw)), EVOREG_OK);
    const int32_t sw = kAlignSceneW, sh = kAlignSceneH;
    const int32_t poses[][2] = {
        {0, 0}, {sw - fw, sh - fh}, {3, 1}, {1, sh - fh},                 // inside
        {-1, 2}, {-3, -1}, {1 - fw, 0}, {-2, sh - fh + 1},                // left, corners, 1 wide
        {sw - fw + 2, 1}, {sw - 1, sh - 2}, {sw - fw + 1, -fh + 1},      // right, bottom, top
        {sw, 0}, {-fw, -fh}, {0, sh},                                     // outside
    };
    for (size_t off = 0; off < 4; ++off)
        for (int32_t r = 0; r < 4; ++r) {
            const size_t stride = size_t(sw + r);
            const evoreg_image scene_view = {buf.scene + off, sw, sh, stride};
            evoreg_config c;
            if (evoreg_config_init(&c, sw, sh, tw, th) != EVOREG_OK) {
                CHECK(false);
                return;
            }
            c.method = EVOREG_METHOD_ANNEALING;
            c.preprocess = EVOREG_PREPROCESS_NONE;
            c.cache_slots = 1;
            c.s_min = s < EVOREG_REAL(0.5) ? s : EVOREG_REAL(0.5);
            c.s_max = s;
            c.penalty = EVOREG_REAL(12.75);
            size_t need = 0;
            CHECK_EQ(evoreg_workspace_size(&c, sw, sh, tw, th, &need), EVOREG_OK);
            CHECK(need <= kAlignEvalBytes);
            if (need > kAlignEvalBytes) return;
            for (const auto &p : poses) {
                const int32_t x = p[0], y = p[1];
                // The reference: the objective's formula, byte by byte.
                uint64_t sum = 0, n_in = 0;
                for (int32_t j = 0; j < fh; ++j)
                    for (int32_t i = 0; i < fw; ++i) {
                        const int32_t sx = x + i, sy = y + j;
                        if (sx < 0 || sx >= sw || sy < 0 || sy >= sh) continue;
                        const int32_t d = int32_t(scene_view.pixels[size_t(sy) * stride + size_t(sx)]) -
                                          int32_t(buf.ref[size_t(j) * size_t(fw) + size_t(i)]);
                        sum += uint64_t(d * d);
                        ++n_in;
                    }
                const uint64_t n_out = uint64_t(fw) * uint64_t(fh) - n_in;
                int64_t want = int64_t(c.penalty) * int64_t(n_out);
                if (n_in != 0)
                    want += int64_t(((sum / n_in) << 16) + (((sum % n_in) << 16) + n_in / 2) / n_in);
                evoreg_evaluation e;
                e.error = -1;
                const evoreg_pose pose = {x, y, s};
                const evoreg_status st =
                    evoreg_evaluate(&scene_view, &t, &c, pose, buf.eval, kAlignEvalBytes, &e);
                ++align_cases;
                const bool ok = st == EVOREG_OK && e.error == want && e.fw == fw && e.fh == fh &&
                                e.n_in == n_in && e.n_out == n_out;
                if (ok) continue;
                if (++align_failures <= 8) {
                    runner_write("  ssd mismatch: template ");
                    runner::write_int(tw);
                    runner_write("x");
                    runner::write_int(th);
                    runner_write(" s ");
                    runner::write_int(s);
                    runner_write(", scene offset ");
                    runner::write_int(int64_t(off));
                    runner_write(" stride ");
                    runner::write_int(int64_t(stride));
                    runner_write(", pose (");
                    runner::write_int(x);
                    runner_write(", ");
                    runner::write_int(y);
                    runner_write("): status ");
                    runner::write_int(st);
                    runner_write(", error ");
                    runner::write_int(e.error);
                    runner_write(", want ");
                    runner::write_int(want);
                    runner_write("\n");
                }
            }
        }
}

void ssd_at_every_alignment() {
    const AlignBuffers buf = align_buffers();
    align_cases = align_failures = 0;
    for (int pass = 0; pass < 2; ++pass) {
        // Random bytes, then the extremes: a scene of 255 against a
        // template of 0, every square 255^2.
        for (size_t i = 0; i < kAlignSceneBytes; ++i) buf.scene[i] = pass == 0 ? align_byte() : 255;
        for (size_t i = 0; i < kAlignTmplBytes; ++i) buf.tmpl[i] = pass == 0 ? align_byte() : 0;
        // Every width 1..64 at scale 1, 4..6 rows (1 row at every seventh).
        for (int32_t w = 1; w <= kAlignTmplMaxW; ++w)
            align_case(buf, w, w % 7 == 0 ? 1 : 4 + w % 3, EVOREG_REAL(1.0));
        // Resampled footprints: 40x5 to 20x3, 52x7 and 64x8.
        align_case(buf, 40, 5, EVOREG_REAL(0.5));
        align_case(buf, 40, 5, EVOREG_REAL(1.3));
        align_case(buf, 40, 5, EVOREG_REAL(1.6));
    }
    CHECK_EQ(align_failures, 0u);
    CHECK_EQ(align_cases, 2u * (64u + 3u) * 16u * 14u);
}

// ssd_sweep (the pyramid's scan; on target the assembly kernels, five
// positions a pass on M4, four on M0) against the sum byte by byte at every
// scene phase and stride residue: widths 1..40, 1..5 rows, 1..13 positions
// (every remainder, taken either way), and the word past the last sum
// untouched.
// (Its fallback for w * h > 33025 on Cortex-M4 needs more RAM than the M0's.)
constexpr int32_t kSweepMaxW = 40, kSweepMaxCount = 13;
void sweep_at_every_alignment() {
    const AlignBuffers buf = align_buffers();
    uint32_t cases = 0, failures = 0;
    uint32_t sums[kSweepMaxCount + 1];
    for (int pass = 0; pass < 2; ++pass) {
        for (size_t i = 0; i < kAlignSceneBytes; ++i) buf.scene[i] = pass == 0 ? align_byte() : 255;
        for (size_t i = 0; i < kAlignTmplBytes; ++i) buf.tmpl[i] = pass == 0 ? align_byte() : 0;
        for (int32_t w = 1; w <= kSweepMaxW; ++w)
            for (int32_t count = 1; count <= kSweepMaxCount; ++count) {
                const int32_t h = 1 + (w + count) % 5;
                for (size_t off = 0; off < 4; ++off)
                    for (int32_t r = 0; r < 4; ++r) {
                        const size_t stride = size_t(kAlignSceneW + r);
                        const uint8_t *a = buf.scene + off + stride;  // from row 1
                        for (auto &v : sums) v = 0xDEADBEEFu;
                        evoreg_q16::ssd_sweep(a, stride, buf.tmpl, w, h, count, sums);
                        bool ok = sums[count] == 0xDEADBEEFu;
                        int32_t bad = -1;
                        uint32_t want = 0;
                        for (int32_t k = 0; k < count && ok; ++k) {
                            want = 0;
                            for (int32_t j = 0; j < h; ++j)
                                for (int32_t i = 0; i < w; ++i) {
                                    const int32_t d = int32_t(a[size_t(j) * stride + size_t(k + i)]) -
                                                      int32_t(buf.tmpl[j * w + i]);
                                    want += uint32_t(d * d);
                                }
                            if (sums[k] != want) ok = false, bad = k;
                        }
                        ++cases;
                        if (ok || ++failures > 8) continue;
                        runner_write("  ssd_sweep mismatch: ");
                        runner::write_int(w);
                        runner_write("x");
                        runner::write_int(h);
                        runner_write(" at ");
                        runner::write_int(count);
                        runner_write(" positions, scene offset ");
                        runner::write_int(int64_t(off));
                        runner_write(" stride ");
                        runner::write_int(int64_t(stride));
                        runner_write(": position ");
                        runner::write_int(bad);
                        runner_write(" sum ");
                        runner::write_int(bad < 0 ? int64_t(sums[count]) : int64_t(sums[bad]));
                        runner_write(", want ");
                        runner::write_int(bad < 0 ? int64_t(0xDEADBEEFu) : int64_t(want));
                        runner_write("\n");
                    }
            }
    }
    CHECK_EQ(failures, 0u);
    CHECK_EQ(cases, 2u * uint32_t(kSweepMaxW) * uint32_t(kSweepMaxCount) * 16u);
}

}  // namespace

int main(int argc, char **argv) {
    print_table = argc > 1 && argv != nullptr && argv[1][0] == '-';
    synthesise();
    runner::run(registers_like_the_host, "registers_like_the_host");
    runner::run(simplex_finds_truth, "simplex_finds_truth");
    runner::run(workspace_macros_match_function, "workspace_macros_match_function");
    runner::run(too_small_workspace_fails, "too_small_workspace_fails");
    runner::run(ssd_at_every_alignment, "ssd_at_every_alignment");
    runner::run(sweep_at_every_alignment, "sweep_at_every_alignment");
    return runner::finish();
}
