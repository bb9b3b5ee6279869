// The fixed-point library on target: a 64x64 scene and a 24x20 template,
// synthesised in code, registered by every method (and by four with the
// zero-mean objective: three, within the M0's RAM; and with a sixth of the
// template occluded and masked: the simplex's grid, auto with either
// objective); pose, error and
// evaluation count must equal the values the host's fixed build produced
// (stored below), so x86-64, Cortex-M4 and Cortex-M0 agree bit for bit.
// Also: the workspace macros equal the function, and a workspace one
// alignment short fails cleanly; and the SSD kernel (the assembly loops on
// target) gives the objective's exact error at every row alignment (below,
// ssd_at_every_alignment), and so does the pyramid scan's row of SSDs
// (sweep_at_every_alignment); the resampler and the pyramid's 2x2 halving
// (their assembly on target) give their rules' bytes at every size and
// alignment (resample_at_every_alignment, halve_at_every_alignment). Runs
// on the host too (make test), where `target_tests --print` prints the
// table of expected values.

// The static workspaces' sizes: the header's static-linking section.
#define EVOREG_STATIC_LINKING_ONLY

#include <stddef.h>
#include <stdint.h>

#include "../../include/evoreg.h"
#include "../../lib/kernels/box_filter.h"
#include "../../lib/kernels/resample.h"
#include "../../lib/kernels/ssd.h"
#include "../runner.h"

namespace {

constexpr int32_t kSceneW = 64, kSceneH = 64, kTmplW = 24, kTmplH = 20;
constexpr int32_t kTruthX = 30, kTruthY = 25;  // region 12x10, upscaled by 2

// Smooth blobs plus a little hash noise: structure at the coarse scale for
// the pre-processing and texture at the fine one. Integer arithmetic only,
// at compile time: the scene is in flash, so that the boards' 16 KB of RAM
// leave the stack room (the M0's test image had 200 bytes to spare).
struct ScenePixels {
    uint8_t p[kSceneW * kSceneH];
};
constexpr ScenePixels synthesise_scene() {
    constexpr int32_t blobs[][4] = {
        // centre x, centre y, radius, amplitude
        {12, 14, 11, 90}, {40, 30, 9, -70}, {34, 28, 5, 60}, {52, 50, 13, 80}, {20, 48, 8, -60},
    };
    ScenePixels s{};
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
            s.p[y * kSceneW + x] = static_cast<uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
        }
    return s;
}
constexpr ScenePixels scene_data = synthesise_scene();
const uint8_t *const scene_pixels = scene_data.p;
uint8_t tmpl_pixels[kTmplW * kTmplH];

// The masked rows' template: its top-left 10x8 (a sixth of it) inverted, as
// an occluder would change it, and the mask that leaves those pixels out.
constexpr int32_t kHiddenW = 10, kHiddenH = 8;
struct MaskPixels {
    uint8_t p[kTmplW * kTmplH];
};
constexpr MaskPixels synthesise_mask() {
    MaskPixels m{};
    for (int32_t y = 0; y < kTmplH; ++y)
        for (int32_t x = 0; x < kTmplW; ++x) m.p[y * kTmplW + x] = x < kHiddenW && y < kHiddenH ? 0 : 255;
    return m;
}
constexpr MaskPixels mask_data = synthesise_mask();
uint8_t occluded_pixels[kTmplW * kTmplH];

// The template: the truth's region upscaled by the library's resampler.
void synthesise() {
    const evoreg_image region = {scene_pixels + kTruthY * kSceneW + kTruthX, 12, 10, kSceneW};
    evoreg_resample(&region, tmpl_pixels, kTmplW, kTmplH, kTmplW);
    for (int32_t k = 0; k < kTmplW * kTmplH; ++k)
        occluded_pixels[k] = mask_data.p[k] != 0 ? tmpl_pixels[k] : uint8_t(255 - tmpl_pixels[k]);
}

const evoreg_image scene = {scene_pixels, kSceneW, kSceneH, kSceneW};
const evoreg_image tmpl = {tmpl_pixels, kTmplW, kTmplH, kTmplW};
const evoreg_image occluded = {occluded_pixels, kTmplW, kTmplH, kTmplW};
const evoreg_image mask = {mask_data.p, kTmplW, kTmplH, kTmplW};

constexpr uint32_t kSlots = 2;
constexpr uint32_t kBudget = 300;

// The largest method scratch: the pyramid and a population, or the
// simplex's grid at factor 1.
// The zero-mean objective's rows go with the pyramid alone (auto): the
// M0's 16 KB hold no more.
constexpr size_t kMax2(size_t a, size_t b) { return a > b ? a : b; }
// The masked rows add the template levels' masks (and the grid's) and the
// cache's masks.
constexpr size_t kPyramidScratch = EVOREG_PYRAMID_BYTES(kSceneW, kSceneH, kTmplW, kTmplH, kTmplW, kTmplH, 4) +
                                   kMax2(EVOREG_ZNCC_BYTES(kSceneW) + EVOREG_MASK_LEVEL_BYTES(kTmplW, kTmplH),
                                         EVOREG_POPULATION_BYTES(30));
constexpr size_t kGridScratch =
    EVOREG_PREPROCESS_BYTES(kSceneW, kSceneH, kTmplW, kTmplH, 1) + EVOREG_MASK_GRID_BYTES(kTmplW, kTmplH, 1);
// The exhaustive's window (below): +-4 px around the truth, footprints up to
// 0.6 of the template.
constexpr int32_t kWindow = 4;
// Its covers: the window and the footprint at s_max = 0.6 (14 x 12).
constexpr int32_t kExhaustiveFw = 14, kExhaustiveFh = 12;
constexpr long long kExhaustiveCoverW =
    EVOREG_EXHAUSTIVE_COVER(kSceneW, kTruthX - kWindow, kTruthX + kWindow, kExhaustiveFw);
constexpr long long kExhaustiveCoverH =
    EVOREG_EXHAUSTIVE_COVER(kSceneH, kTruthY - kWindow, kTruthY + kWindow, kExhaustiveFh);
constexpr size_t kExhaustiveScratch = kMax2(EVOREG_EXHAUSTIVE_BYTES(kExhaustiveCoverW, kExhaustiveCoverH),
                                            EVOREG_EXHAUSTIVE_ZNCC_BYTES(kExhaustiveCoverW, kExhaustiveCoverH));
alignas(16) uint8_t workspace[EVOREG_WORKSPACE_SIZE(
    EVOREG_MASK_CACHE_BYTES(kTmplW, kTmplH, kSlots),
    kMax2(kExhaustiveScratch, kMax2(kPyramidScratch, kGridScratch)))];

// The paper's pre-processing (the simplex's grid, none for the others)
// unless `pyramid`.
evoreg_config config_for(evoreg_method method, bool pyramid = false,
                         evoreg_objective objective = EVOREG_OBJECTIVE_SSD) {
    evoreg_config c;
    evoreg_config_init(&c, kSceneW, kSceneH, kTmplW, kTmplH);
    c.method = method;
    c.objective = objective;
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
    evoreg_objective objective;  // SSD unless named
    bool masked = false;  // the occluded template and its mask
};

// Produced by the host's fixed build: `build/fixed/port/target_tests --print`.
const Expected expected[] = {
    {EVOREG_METHOD_EXHAUSTIVE, false, 30, 25, 32768, 352802, 20, EVOREG_OBJECTIVE_SSD},
    {EVOREG_METHOD_SIMPLEX, false, 30, 25, 33777, 352802, 115, EVOREG_OBJECTIVE_SSD},
    {EVOREG_METHOD_ANNEALING, false, 32, 26, 25554, 6313301, 300, EVOREG_OBJECTIVE_SSD},
    {EVOREG_METHOD_GENETIC, false, 11, 40, 24965, 39468146, 243, EVOREG_OBJECTIVE_SSD},
    {EVOREG_METHOD_SWARM, false, 30, 25, 31166, 3070659, 300, EVOREG_OBJECTIVE_SSD},
    {EVOREG_METHOD_AUTO, true, 30, 25, 32768, 352802, 273, EVOREG_OBJECTIVE_SSD},
    {EVOREG_METHOD_SIMPLEX, true, 30, 25, 32768, 352802, 300, EVOREG_OBJECTIVE_SSD},
    {EVOREG_METHOD_ANNEALING, true, 30, 25, 32768, 352802, 300, EVOREG_OBJECTIVE_SSD},
    {EVOREG_METHOD_GENETIC, true, 30, 25, 32768, 352802, 300, EVOREG_OBJECTIVE_SSD},
    {EVOREG_METHOD_SWARM, true, 30, 25, 32768, 352802, 300, EVOREG_OBJECTIVE_SSD},
    {EVOREG_METHOD_EXHAUSTIVE, false, 30, 25, 32768, 316512, 161, EVOREG_OBJECTIVE_ZNCC},
    {EVOREG_METHOD_SIMPLEX, false, 30, 25, 33777, 316512, 97, EVOREG_OBJECTIVE_ZNCC},
    {EVOREG_METHOD_AUTO, true, 30, 25, 32768, 316512, 300, EVOREG_OBJECTIVE_ZNCC},
    {EVOREG_METHOD_SIMPLEX, false, 30, 25, 33777, 359137, 85, EVOREG_OBJECTIVE_SSD, true},
    {EVOREG_METHOD_AUTO, true, 30, 25, 32768, 359137, 274, EVOREG_OBJECTIVE_SSD, true},
    {EVOREG_METHOD_AUTO, true, 30, 25, 32768, 315355, 300, EVOREG_OBJECTIVE_ZNCC, true},
};

bool print_table = false;

void registers_like_the_host() {
    if (print_table) runner_write("--- expected values ---\n");
    for (const Expected &e : expected) {
        evoreg_config c = config_for(e.method, e.pyramid, e.objective);
        if (e.masked) c.mask = mask;
        evoreg_result r;
        const evoreg_status st =
            evoreg_register(&scene, e.masked ? &occluded : &tmpl, &c, workspace, sizeof workspace, &r);
        CHECK_EQ(st, EVOREG_OK);
        if (st != EVOREG_OK) continue;
        CHECK_EQ(r.saturated, 0);
        const bool as_expected = r.pose.x == e.x && r.pose.y == e.y && r.pose.s == e.s &&
                                 r.error == e.error && r.evaluations == e.evaluations;
        // The row as this build has it: the table's source, or what a
        // failing check got.
        if (print_table || !as_expected) {
            runner_write(print_table ? "    {" : "  got {");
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
            runner_write(e.objective == EVOREG_OBJECTIVE_ZNCC ? ", EVOREG_OBJECTIVE_ZNCC" : ", EVOREG_OBJECTIVE_SSD");
            runner_write(e.masked ? ", true},\n" : "},\n");
            if (print_table) continue;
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
    for (int zncc = 0; zncc < 2; ++zncc)
    for (int pyramid = 0; pyramid < 2; ++pyramid)
    for (int m = 0; m < EVOREG_METHOD_COUNT_; ++m) {
        const evoreg_config c = config_for(static_cast<evoreg_method>(m), pyramid != 0,
                                           zncc ? EVOREG_OBJECTIVE_ZNCC : EVOREG_OBJECTIVE_SSD);
        int32_t fw = 0, fh = 0;
        CHECK_EQ(evoreg_footprint(kTmplW, kTmplH, c.s_max, &fw, &fh), EVOREG_OK);
        size_t scratch = 0;
        if (m == EVOREG_METHOD_SIMPLEX && !pyramid)
            scratch = EVOREG_PREPROCESS_BYTES(kSceneW, kSceneH, kTmplW, kTmplH, c.simplex.preprocess_factor);
        if ((pyramid && m != EVOREG_METHOD_EXHAUSTIVE) || m == EVOREG_METHOD_AUTO)
            scratch = EVOREG_PYRAMID_BYTES(kSceneW, kSceneH, kTmplW, kTmplH, fw, fh, c.pyramid.candidates) +
                      (zncc ? EVOREG_ZNCC_BYTES(kSceneW) : 0);
        if (m == EVOREG_METHOD_GENETIC) scratch += EVOREG_POPULATION_BYTES(kBudget / 10);
        if (m == EVOREG_METHOD_SWARM) scratch += EVOREG_POPULATION_BYTES(c.swarm.size);
        if (m == EVOREG_METHOD_EXHAUSTIVE)
            scratch = zncc ? EVOREG_EXHAUSTIVE_ZNCC_BYTES(EVOREG_EXHAUSTIVE_COVER(kSceneW, c.x_min, c.x_max, fw),
                                                          EVOREG_EXHAUSTIVE_COVER(kSceneH, c.y_min, c.y_max, fh))
                           : EVOREG_EXHAUSTIVE_BYTES(EVOREG_EXHAUSTIVE_COVER(kSceneW, c.x_min, c.x_max, fw),
                                                     EVOREG_EXHAUSTIVE_COVER(kSceneH, c.y_min, c.y_max, fh));
        size_t n = 0;
        CHECK_EQ(evoreg_workspace_size(&c, kSceneW, kSceneH, kTmplW, kTmplH, &n), EVOREG_OK);
        CHECK_EQ(n, EVOREG_WORKSPACE_SIZE(EVOREG_CACHE_BYTES(fw, fh, c.cache_slots), scratch));
        // The buffer holds every run registers_like_the_host() makes (the
        // zero-mean objective's with a population are sized, not run).
        const bool population = m == EVOREG_METHOD_GENETIC || m == EVOREG_METHOD_SWARM;
        CHECK((zncc && pyramid && population) || n <= sizeof workspace);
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

// The SSD kernel at every alignment (lib/kernels/ssd.cpp's assembly, in
// lib/kernels/arm/, on target: the Thumb-2 DSP loop on M4, the Thumb-1 loop
// on M0; the plain loop on the host), through evoreg_evaluate(): the
// scene's pixels start at offsets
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
            c.objective = EVOREG_OBJECTIVE_SSD;  // the SSD kernel's error, checked by hand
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


// The resampler (lib/kernels/resample.cpp: the DSP assembly on M4, the Thumb-1 loop
// on M0, the plain loop on the host) against resample.h's rule computed
// here byte by byte, with the 64-bit division it states: whole resamples
// (resample(), as the cache fills a footprint and evoreg_resample() writes
// one) and rows from column taps (resample_taps(), a streamed footprint's
// rows, whole and in parts); every size 1..24 to 1..24 across (1..5 rows to
// 1..4, so 1-pixel sides either way), then wider ones across the kernels'
// tiles of 48 and groups of 4 (shrinks to 5:1, enlargements whose last
// pixels take the last source column, wholly or from mid-tile); the source
// at every row phase and stride residue, the destination at every phase
// and with padded rows; random bytes with both extremes common, then all
// 255 (every blend at its largest) and all 0. Every pixel must equal the
// rule's, and no byte outside the destination's pixels may change. The
// buffers are carved from `workspace`, as above.
constexpr size_t kRsSrcBytes = 2048, kRsDstBytes = 1280;
constexpr int32_t kRsMaxTaps = 300;
static_assert(kRsSrcBytes + kRsDstBytes + kRsMaxTaps * sizeof(evoreg_q16::Tap) <= sizeof workspace,
              "the resampler test's buffers fit the workspace");
constexpr uint8_t kSentinel = 0xA7;

uint32_t ref_position(int32_t i, int32_t n, int32_t m) {
    const uint64_t num = uint64_t(2 * i + 1) * uint64_t(m) * 256u + uint64_t(n);
    int64_t uq = int64_t(num / (2u * uint64_t(n))) - 128;
    const int64_t last = int64_t(m - 1) * 256;
    if (uq < 0) uq = 0;
    if (uq > last) uq = last;
    return uint32_t(uq);
}

struct RsCase {
    const uint8_t *src;
    size_t src_stride;
    int32_t sw, sh, dw, dh;
    size_t src_off, dst_off, dst_stride;

    uint8_t pixel(int32_t i, int32_t j) const {
        const uint32_t u = ref_position(i, dw, sw), v = ref_position(j, dh, sh);
        const int32_t x0 = int32_t(u >> 8), y0 = int32_t(v >> 8);
        const int32_t x1 = x0 + 1 < sw ? x0 + 1 : sw - 1, y1 = y0 + 1 < sh ? y0 + 1 : sh - 1;
        const uint32_t fx = u & 255u, fy = v & 255u;
        const uint8_t *r0 = src + size_t(y0) * src_stride, *r1 = src + size_t(y1) * src_stride;
        const uint32_t sum = r0[x0] * (256 - fx) * (256 - fy) + r0[x1] * fx * (256 - fy) +
                             r1[x0] * (256 - fx) * fy + r1[x1] * fx * fy;
        return uint8_t((sum + 32768u) >> 16);
    }
};

uint32_t rs_cases = 0, rs_failures = 0;

void rs_mismatch(const char *what, const RsCase &c, int32_t i, int32_t j, int32_t got,
                 int32_t want) {
    if (++rs_failures > 8) return;
    const int64_t v[] = {c.sw, c.sh, c.dw, c.dh, int64_t(c.src_off), int64_t(c.src_stride),
                         int64_t(c.dst_off), int64_t(c.dst_stride), i, j, got, want};
    const char *text[] = {" mismatch: ", "x", " -> ", "x", ", source offset ", " stride ",
                          ", destination offset ", " stride ", ": byte (", ", ", ") ", ", want "};
    runner_write("  ");
    runner_write(what);
    for (size_t k = 0; k < 12; ++k) {
        runner_write(text[k]);
        runner::write_int(v[k]);
    }
    runner_write("\n");
}

// One size at one alignment, both entry points; `k` picks which pixels of
// each row resample_taps() makes.
void rs_case(uint8_t *src_buf, uint8_t *dst_buf, evoreg_q16::Tap *room, const int32_t size[4],
             size_t src_off, size_t src_pad, size_t dst_off, size_t dst_pad, uint32_t k) {
    const int32_t sw = size[0], sh = size[1], dw = size[2], dh = size[3];
    const RsCase c = {src_buf + src_off, size_t(sw) + src_pad, sw, sh, dw, dh,
                      src_off, dst_off, size_t(dw) + dst_pad};
    const size_t dst_bytes = dst_off + c.dst_stride * size_t(dh) + 4;
    if (src_off + c.src_stride * size_t(sh) > kRsSrcBytes || dst_bytes > kRsDstBytes ||
        dw > kRsMaxTaps) {
        CHECK(false);
        return;
    }
    uint8_t *dst = dst_buf + dst_off;
    for (int pass = 0; pass < 2; ++pass) {
        for (size_t b = 0; b < dst_bytes; ++b) dst_buf[b] = kSentinel;
        // Row j's pixels [i0, i1): all of them for resample().
        const auto range = [&](int32_t j, int32_t *i0, int32_t *i1) {
            *i0 = 0, *i1 = dw;
            if (pass == 0 || (k + uint32_t(j)) % 3 == 0) return;
            *i0 = int32_t((k + 7u * uint32_t(j)) % uint32_t(dw));
            *i1 = *i0 + 1 + int32_t((k + 5u * uint32_t(j)) % uint32_t(dw - *i0));
        };
        if (pass == 0) {
            const evoreg_q16::ImageView view = {c.src, sw, sh, c.src_stride};
            evoreg_q16::resample(view, dst, dw, dh, c.dst_stride);
        } else {
            evoreg_q16::ColumnTaps taps;
            taps.set_room(room);
            const evoreg_q16::Tap *cols = taps.get(sw, dw);
            for (int32_t j = 0; j < dh; ++j) {
                const evoreg_q16::Tap ty = evoreg_q16::AxisTaps(sh, dh, j).next();
                const uint8_t *r0 = c.src + size_t(ty.i0) * c.src_stride;
                const uint8_t *r1 = ty.step ? r0 + c.src_stride : r0;
                int32_t i0, i1;
                range(j, &i0, &i1);
                uint8_t *out = dst + size_t(j) * c.dst_stride + size_t(i0);
                evoreg_q16::resample_taps(r0, r1, ty, cols + i0, i1 - i0, out);
            }
        }
        ++rs_cases;
        for (size_t b = 0; b < dst_bytes; ++b) {
            const int32_t j = b < dst_off ? -1 : int32_t((b - dst_off) / c.dst_stride);
            const int32_t i = b < dst_off ? -1 : int32_t((b - dst_off) % c.dst_stride);
            int32_t i0 = 0, i1 = 0;
            if (j >= 0 && j < dh) range(j, &i0, &i1);
            const int32_t want = i >= i0 && i < i1 ? c.pixel(i, j) : kSentinel;
            if (dst_buf[b] == want) continue;
            rs_mismatch(pass == 0 ? "resample" : "resample_taps", c, i, j, dst_buf[b], want);
            break;
        }
    }
}

void fill_source(uint8_t *src_buf, int fill) {
    for (size_t b = 0; b < kRsSrcBytes; ++b)
        src_buf[b] = fill == 0 ? align_byte() : (fill == 1 ? 255 : 0);
}

void resample_at_every_alignment() {
    uint8_t *src_buf = workspace;
    uint8_t *dst_buf = src_buf + kRsSrcBytes;
    evoreg_q16::Tap *room = reinterpret_cast<evoreg_q16::Tap *>(dst_buf + kRsDstBytes);
    rs_cases = rs_failures = 0;
    uint32_t expect = 0;
    for (int fill = 0; fill < 3; ++fill) {
        fill_source(src_buf, fill);
        // Every size 1..24 to 1..24 across, the rows varying with it; each
        // size at four of the 256 alignments (source offset and stride,
        // destination offset and stride), all of them over the sizes.
        for (int32_t sw = 1; sw <= 24; ++sw)
            for (int32_t dw = 1; dw <= 24; ++dw)
                for (uint32_t a = 0; a < 4; ++a) {
                    const int32_t size[4] = {sw, 1 + (sw + 2 * dw) % 5, dw, 1 + (3 * sw + dw) % 4};
                    const uint32_t k = uint32_t(sw * 24 + dw) * 4u + a;
                    rs_case(src_buf, dst_buf, room, size, k & 3, (k >> 2) & 3, (k >> 4) & 3,
                            (k >> 6) & 3, k);
                    expect += 2;
                }
        // Wider: either side of a tile (48) and of its groups, 2:1 to 5:1,
        // enlargements (the last tile wholly, or from mid-tile, of the last
        // source column), 1-pixel sides, the paper case's sizes.
        static const int16_t wide[][4] = {
            {47, 2, 47, 3},   {48, 1, 48, 1},   {49, 2, 49, 2},   {96, 2, 48, 2},  {98, 3, 49, 2},
            {100, 2, 50, 2},  {102, 2, 51, 3},  {190, 2, 95, 2},  {192, 2, 96, 1}, {194, 2, 97, 2},
            {150, 2, 145, 2}, {300, 2, 100, 2}, {301, 3, 101, 2}, {600, 3, 120, 2},
            {520, 2, 173, 2}, {40, 3, 97, 2},   {37, 2, 50, 3},   {45, 2, 98, 2},  {1, 2, 90, 3},
            {2, 3, 150, 2},   {90, 2, 1, 2},    {127, 2, 260, 2}, {170, 3, 85, 3}, {85, 3, 74, 3},
            {42, 4, 22, 3},   {40, 3, 52, 4},   {170, 2, 35, 2},  {255, 1, 254, 1}, {75, 7, 75, 4},
            {33, 2, 99, 2},
        };
        for (const auto &w : wide)
            for (uint32_t a = 0; a < 4; ++a) {
                const int32_t size[4] = {w[0], w[1], w[2], w[3]};
                const uint32_t k = uint32_t(w[0] + w[2]) * 5u + a * 0x55u;
                rs_case(src_buf, dst_buf, room, size, a, (k >> 2) & 3, (a + 1) & 3, k & 3, k);
                expect += 2;
            }
    }
    CHECK_EQ(rs_failures, 0u);
    CHECK_EQ(rs_cases, expect);
}

// The pyramid's 2x2 means (box_halve: on M4 the DSP loop) against
// (a + b + c + d + 2) >> 2 byte by byte: widths 2..40 and wider across the
// kernel's passes of 4, 2..7 rows (odd sides drop their last column and
// row), the source at every phase and stride residue, the destination at
// every phase; no byte outside the w/2 x h/2 output written.
void halve_at_every_alignment() {
    uint8_t *src_buf = workspace;
    uint8_t *dst_buf = src_buf + kRsSrcBytes;
    uint32_t cases = 0, failures = 0, expect = 0;
    const auto one = [&](int32_t w, int32_t h, uint32_t k) {
        const size_t src_off = k & 3, stride = size_t(w) + ((k >> 2) & 3), dst_off = (k >> 4) & 3;
        const size_t out_bytes = size_t(w / 2) * size_t(h / 2), dst_bytes = dst_off + out_bytes + 4;
        if (src_off + stride * size_t(h) > kRsSrcBytes || dst_bytes > kRsDstBytes) {
            CHECK(false);
            return;
        }
        for (size_t b = 0; b < dst_bytes; ++b) dst_buf[b] = kSentinel;
        const uint8_t *src = src_buf + src_off;
        const evoreg_q16::ImageView view = {src, w, h, stride};
        evoreg_q16::box_halve(view, dst_buf + dst_off);
        ++cases;
        for (size_t b = 0; b < dst_bytes; ++b) {
            int32_t want = kSentinel, i = -1, j = -1;
            if (b >= dst_off && b < dst_off + out_bytes) {
                i = int32_t((b - dst_off) % size_t(w / 2));
                j = int32_t((b - dst_off) / size_t(w / 2));
                const uint8_t *p = src + size_t(2 * j) * stride + size_t(2 * i);
                want = (p[0] + p[1] + p[stride] + p[stride + 1] + 2) >> 2;
            }
            if (dst_buf[b] == want) continue;
            if (++failures <= 8) {
                const int64_t v[] = {w, h, int64_t(src_off), int64_t(stride), int64_t(dst_off),
                                     i, j, dst_buf[b], want};
                const char *text[] = {"  box_halve mismatch: ", "x", ", source offset ", " stride ",
                                      ", destination offset ", ": byte (", ", ", ") ", ", want "};
                for (size_t t = 0; t < 9; ++t) {
                    runner_write(text[t]);
                    runner::write_int(v[t]);
                }
                runner_write("\n");
            }
            break;
        }
    };
    for (int fill = 0; fill < 3; ++fill) {
        fill_source(src_buf, fill);
        for (int32_t w = 2; w <= 40; ++w)
            for (int32_t h = 2; h <= 7; ++h)
                for (uint32_t a = 0; a < 4; ++a) {
                    one(w, h, uint32_t(w * 7 + h) * 4u + a);
                    ++expect;
                }
        static const int16_t wide[][2] = {{64, 2},  {65, 3},  {100, 2}, {127, 3},
                                          {128, 2}, {129, 2}, {255, 3}, {256, 2},
                                          {257, 2}, {511, 3}, {512, 2}, {170, 4}};
        for (const auto &c : wide)
            for (uint32_t a = 0; a < 16; ++a) {
                one(c[0], c[1], a * 5u);
                ++expect;
            }
    }
    CHECK_EQ(failures, 0u);
    CHECK_EQ(cases, expect);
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
    runner::run(resample_at_every_alignment, "resample_at_every_alignment");
    runner::run(halve_at_every_alignment, "halve_at_every_alignment");
    return runner::finish();
}
