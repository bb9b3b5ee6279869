// The firmware whose flash `make port` reports (port/flash_share.awk reads
// its link map), in two builds:
//  - PROBE_METHOD=EVOREG_METHOD_x, linked with a library built with
//    -DEVOREG_METHODS=EVOREG_METHOD_x: a firmware that calls one method, as
//    the integration guide does (config_init, workspace_size, register).
//    `make port-test` runs it: the method registers a small scene, every
//    other method is refused with EVOREG_ERR_METHOD, and a template mask
//    or an angle range other than [0, 0] (the library is built without
//    either) with EVOREG_ERR_CONFIG; the result's angle is 0 and its centre
//    the footprint's.
//  - PROBE_ALL, linked with the whole library: every entry point of the
//    header is called, with the method read at run time, so nothing the
//    library can do is left out (built, not run).
#include <stddef.h>
#include <stdint.h>

#define EVOREG_STATIC_LINKING_ONLY /* evoreg_method_info */
#include "../../include/evoreg.h"
#include "../target/semihost.h"

namespace {

constexpr int32_t kSceneW = 48, kSceneH = 40, kTmplW = 16, kTmplH = 12;
constexpr int32_t kTruthX = 20, kTruthY = 14;  // region 8x6, upscaled by 2

uint8_t scene_pixels[kSceneW * kSceneH];
uint8_t tmpl_pixels[kTmplW * kTmplH];
// Room for every method, with the registration's state (EVOREG_STATE_BYTES).
alignas(16) uint8_t workspace[8192];

void synthesise() {
    for (int32_t y = 0; y < kSceneH; ++y)
        for (int32_t x = 0; x < kSceneW; ++x) {
            const uint32_t h = (static_cast<uint32_t>(x) * 73856093u) ^ (static_cast<uint32_t>(y) * 19349663u);
            const int32_t dx = x - 24, dy = y - 17;
            int32_t v = 60 + 2 * x + y + static_cast<int32_t>((h >> 9) % 23);
            if (dx * dx + dy * dy < 64) v += 80;
            scene_pixels[y * kSceneW + x] = static_cast<uint8_t>(v > 255 ? 255 : v);
        }
    const evoreg_image region = {scene_pixels + kTruthY * kSceneW + kTruthX, 8, 6, kSceneW};
    evoreg_resample(&region, tmpl_pixels, kTmplW, kTmplH, kTmplW);
}

const evoreg_image scene = {scene_pixels, kSceneW, kSceneH, kSceneW};
const evoreg_image tmpl = {tmpl_pixels, kTmplW, kTmplH, kTmplW};

// A small case each method finishes quickly: s in [0.4, 0.6], budget 60;
// the exhaustive over +-3 px around the truth.
[[maybe_unused]] evoreg_status register_with(evoreg_method method, evoreg_result *r) {
    evoreg_config c;
    evoreg_status st = evoreg_config_init(&c, kSceneW, kSceneH, kTmplW, kTmplH);
    if (st != EVOREG_OK) return st;
    c.method = method;
    c.s_min = EVOREG_REAL(0.4), c.s_max = EVOREG_REAL(0.6);
    c.cache_slots = 2;
    c.budget = 60;
    if (method == EVOREG_METHOD_EXHAUSTIVE) {
        c.x_min = kTruthX - 3, c.x_max = kTruthX + 3, c.y_min = kTruthY - 3, c.y_max = kTruthY + 3;
        c.budget = 100000;
    }
    size_t need = 0;
    st = evoreg_workspace_size(&c, kSceneW, kSceneH, kTmplW, kTmplH, &need);
    if (st == EVOREG_OK && need > sizeof workspace) st = EVOREG_ERR_WORKSPACE;
    if (st == EVOREG_OK) st = evoreg_register(&scene, &tmpl, &c, workspace, need, r);
    return st;
}

[[maybe_unused]] void write_int(int64_t v) {
    char text[24];
    int at = 23;
    text[at] = '\0';
    uint64_t u = v < 0 ? 0 - static_cast<uint64_t>(v) : static_cast<uint64_t>(v);
    do text[--at] = static_cast<char>('0' + u % 10); while ((u /= 10) != 0);
    if (v < 0) text[--at] = '-';
    semihost_write(text + at);
}

}  // namespace

#ifdef PROBE_METHOD
int main(int, char **) {
    synthesise();
    evoreg_result r;
    const evoreg_status st = register_with(PROBE_METHOD, &r);
    // The truth, or something is wrong (a stack that outgrew the board's
    // 16 KB of RAM once gave the exhaustive other poses from run to run).
    int failed = st != EVOREG_OK || r.pose.x != kTruthX || r.pose.y != kTruthY;
    semihost_write("one-method firmware: ");
    semihost_write(evoreg_method_name(PROBE_METHOD));
    semihost_write(st == EVOREG_OK ? " registers" : " FAILED, status ");
    if (st != EVOREG_OK) write_int(st);
    if (st == EVOREG_OK) {
        semihost_write(" (");
        write_int(r.pose.x);
        semihost_write(", ");
        write_int(r.pose.y);
        semihost_write(")");
        // Without rotation too: angle 0, the unturned footprint's centre.
        if (r.angle != 0 || r.centre_x != (2 * r.pose.x + r.fw) * (EVOREG_REAL(1) / 2) ||
            r.centre_y != (2 * r.pose.y + r.fh) * (EVOREG_REAL(1) / 2)) {
            semihost_write("; the result's angle or centre wrong");
            failed = 1;
        }
    }
    // Every other method is outside the set, refused.
    for (int m = 0; m < EVOREG_METHOD_COUNT_; ++m) {
        if (m == PROBE_METHOD) continue;
        if (register_with(static_cast<evoreg_method>(m), &r) != EVOREG_ERR_METHOD) {
            semihost_write("; not refused: ");
            semihost_write(evoreg_method_name(static_cast<evoreg_method>(m)));
            failed = 1;
        }
    }
    evoreg_config c;
    evoreg_config_init(&c, kSceneW, kSceneH, kTmplW, kTmplH);
    if (c.method != PROBE_METHOD) {
        semihost_write("; evoreg_config_init's method is not the one built");
        failed = 1;
    }
    // Annealing reads the simplex's tolerance, whose default (the
    // header's) it must have without the simplex built.
    if (PROBE_METHOD == EVOREG_METHOD_ANNEALING && c.simplex.tolerance_s != EVOREG_REAL(0.002)) {
        semihost_write("; annealing lacks the simplex's tolerance_s default");
        failed = 1;
    }
    // Built without the template mask (-DEVOREG_MASKS=0): a mask refused.
    c.mask = tmpl;
    size_t need = 0;
    if (evoreg_workspace_size(&c, kSceneW, kSceneH, kTmplW, kTmplH, &need) != EVOREG_ERR_CONFIG) {
        semihost_write("; a mask not refused");
        failed = 1;
    }
    // Built without rotation (-DEVOREG_ROTATION=0): any angle range but
    // [0, 0] refused, within the header's limits or not, a range or not.
    c.mask = evoreg_image{nullptr, 0, 0, 0};
    const evoreg_real ranges[][2] = {{0, EVOREG_REAL(10)},
                                     {EVOREG_REAL(-10), EVOREG_REAL(-10)},
                                     {EVOREG_REAL(10), 0},
                                     {EVOREG_REAL(-200), 0}};
    for (const auto &range : ranges) {
        c.angle_min = range[0], c.angle_max = range[1];
        if (evoreg_workspace_size(&c, kSceneW, kSceneH, kTmplW, kTmplH, &need) !=
            EVOREG_ERR_CONFIG) {
            semihost_write("; an angle range not refused");
            failed = 1;
        }
    }
    semihost_write(failed
                       ? "\n"
                       : "; the 5 others refused (EVOREG_ERR_METHOD), a mask and angle ranges too "
                         "(EVOREG_ERR_CONFIG)\n");
    return failed;
}
#endif

#ifdef PROBE_ALL
// The method and the numbers come from a volatile, so that no call folds.
volatile int probe_input = EVOREG_METHOD_AUTO;

int main(int, char **) {
    synthesise();
    const evoreg_method method = static_cast<evoreg_method>(probe_input);
    int32_t fw = 0, fh = 0;
    evoreg_real d = 0;
    size_t offset = 0, size = 0;
    evoreg_result r;
    evoreg_evaluation e;
    evoreg_config c;
    int sum = evoreg_version();
    sum += evoreg_status_string(static_cast<evoreg_status>(probe_input))[0];
    sum += evoreg_stop_string(static_cast<evoreg_stop>(probe_input))[0];
    sum += evoreg_method_name(method) != nullptr;
    evoreg_method_traits traits = {};
    traits.size = sizeof traits;
    sum += evoreg_method_info(method, &traits);
    sum += evoreg_footprint(kTmplW, kTmplH, EVOREG_REAL(0.5), &fw, &fh);
    sum += evoreg_distance(kTmplW, kTmplH, evoreg_pose{1, 2, EVOREG_REAL(0.5)},
                           evoreg_pose{probe_input, 2, EVOREG_REAL(0.5)}, &d);
    sum += evoreg_layout("evoreg_config", probe_input ? "budget" : nullptr, &offset, &size);
    sum += evoreg_config_init(&c, kSceneW, kSceneH, kTmplW, kTmplH);
    c.method = method;
    sum += evoreg_budget(&c);
    sum += evoreg_swarm_set_preset(&c.swarm, static_cast<evoreg_swarm_preset>(probe_input & 1));
    sum += evoreg_workspace_size(&c, kSceneW, kSceneH, kTmplW, kTmplH, &size);
    sum += evoreg_evaluate(&scene, &tmpl, &c, evoreg_pose{1, 2, EVOREG_REAL(0.5)}, workspace,
                           sizeof workspace, &e);
    sum += evoreg_register(&scene, &tmpl, &c, workspace, sizeof workspace, &r);
    evoreg_result matches[2];
    uint32_t count = 0;
    sum += evoreg_register_all(&scene, &tmpl, &c, workspace, sizeof workspace, matches, 2, &count);
    return sum;
}
#endif
