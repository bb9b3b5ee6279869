// The config's ABI rule (evoreg.h, evoreg_config's size) through the
// library's internals, in both builds: a caller's config is read up to its
// size field and the fields past it get what evoreg_config_init() sets for
// the call's images. The public sizes (EVOREG_CONFIG_SIZE_MIN and up) leave
// only fields whose defaults are 0 past them, where zero-filling would pass
// too; the copy itself (config_over_defaults(), what copy_config() does
// once it has checked the size) is tested here at every size, where fields
// with non-zero defaults (the pyramid's, the pixel budget, every method's)
// lie past it: zero-filling fails.
#define EVOREG_STATIC_LINKING_ONLY /* EVOREG_CONFIG_SIZE_MIN */

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

extern "C" {
#include <cmocka.h>

#include "support.h"
}

#include "../lib/registration/validate.h"

using namespace evoreg;

namespace {

struct Field {
    const char *name;
    size_t offset, size;
};

// Every field of evoreg_config, in order (checked complete below).
#define FIELD(f) {#f, offsetof(evoreg_config, f), sizeof(static_cast<evoreg_config *>(nullptr)->f)},
const Field kFields[] = {
    FIELD(size) FIELD(method) FIELD(x_min) FIELD(x_max) FIELD(y_min) FIELD(y_max)
    FIELD(s_min) FIELD(s_max) FIELD(penalty) FIELD(budget) FIELD(seed) FIELD(cache_slots)
    FIELD(grid_stride) FIELD(scale_step)
    FIELD(simplex.preprocess_factor) FIELD(simplex.preprocess_scales) FIELD(simplex.starts)
    FIELD(simplex.tolerance_s)
    FIELD(annealing.t_start) FIELD(annealing.t_end) FIELD(annealing.stall_iterations)
    FIELD(annealing.restart) FIELD(annealing.initial_step)
    FIELD(genetic.population) FIELD(genetic.crossovers) FIELD(genetic.mutations)
    FIELD(genetic.q) FIELD(genetic.shape)
    FIELD(swarm.size) FIELD(swarm.neighbours) FIELD(swarm.inertia) FIELD(swarm.c_personal)
    FIELD(swarm.c_neighbour) FIELD(swarm.random_factors) FIELD(swarm.initial_velocity)
    FIELD(swarm.tolerance_s)
    FIELD(progress) FIELD(progress_user) FIELD(preprocess) FIELD(pyramid.min_side)
    FIELD(pyramid.candidates) FIELD(pixel_budget) FIELD(workspace_limit) FIELD(certify)
    FIELD(objective) FIELD(min_score)
    FIELD(mask.pixels) FIELD(mask.width) FIELD(mask.height) FIELD(mask.stride)
    FIELD(angle_min) FIELD(angle_max)
};
#undef FIELD
constexpr size_t kFieldCount = sizeof kFields / sizeof kFields[0];

const unsigned char *bytes_of(const evoreg_config &c) { return reinterpret_cast<const unsigned char *>(&c); }

// The list is the whole struct: fields in order, apart by less than 8
// bytes of padding, the last ending where the struct does but for its
// trailing padding. A field appended to the header and not here fails.
void field_list_is_complete(void **) {
    size_t end = 0;
    for (size_t i = 0; i < kFieldCount; ++i) {
        assert_true(kFields[i].offset >= end);
        assert_true(kFields[i].offset - end < 8);
        size_t offset = 5, size = 0;
        assert_ok(evoreg_layout("evoreg_config", kFields[i].name, &offset, &size));
        assert_int_equal(offset, kFields[i].offset);
        assert_int_equal(size, kFields[i].size);
        end = kFields[i].offset + kFields[i].size;
    }
    assert_true(end <= sizeof(evoreg_config));
    assert_true(sizeof(evoreg_config) - end < alignof(evoreg_config));
}

// config_defaults() is evoreg_config_init(), field for field, and fills
// every default even where init refuses (the template does not fit at the
// default scale limits: the caller's own may let it).
void defaults_are_config_init_s(void **) {
    const int32_t cases[][4] = {{256, 256, 50, 40}, {48, 40, 16, 12}, {1, 1, 1, 1},
                                {32767, 3, 5, 2}, {640, 480, 7, 300}};
    for (const auto &z : cases) {
        evoreg_config init, d;
        assert_ok(evoreg_config_init(&init, z[0], z[1], z[2], z[3]));
        memset(&d, 0xa5, sizeof d);
        assert_true(config_defaults(z[0], z[1], z[2], z[3], &d));
        for (const Field &f : kFields)
            assert_memory_equal(bytes_of(d) + f.offset, bytes_of(init) + f.offset, f.size);
    }
    evoreg_config init, d;
    memset(&d, 0, sizeof d);
    assert_int_equal(evoreg_config_init(&init, 4, 4, 100, 100), EVOREG_ERR_NO_FIT);
    assert_false(config_defaults(4, 4, 100, 100, &d));
    assert_int_equal(d.size, sizeof(evoreg_config));
    assert_int_equal(d.pixel_budget, uint64_t(4096) * 16);
    assert_int_equal(d.pyramid.min_side, 6);
    assert_int_equal(d.pyramid.candidates, 4);
}

// At every size from 0 to the whole struct, every byte of every field
// below the size is the caller's and every byte past it is the defaults'
// for the call's images: the caller's config differs from them in every
// byte of every field, and past every field's start below
// EVOREG_CONFIG_SIZE_MIN some default is non-zero (the pixel budget at
// least), so a copy that zero-filled the tail fails here.
// The defaults a config of `size` bytes gets: evoreg_config_init()'s, but
// SSD for a config from before the objective (what its library computed);
// a size that ends inside the mask gets none (below).
evoreg_config defaults_for(const evoreg_config &d, size_t size) {
    evoreg_config c = d;
    if (size < offsetof(evoreg_config, objective) + sizeof c.objective) c.objective = EVOREG_OBJECTIVE_SSD;
    return c;
}

void tail_past_the_size_is_the_defaults(void **) {
    const int32_t sw = 256, sh = 200, tw = 50, th = 40;
    evoreg_config d;
    assert_ok(evoreg_config_init(&d, sw, sh, tw, th));
    evoreg_config caller;
    memset(&caller, 0, sizeof caller);
    unsigned char *cb = reinterpret_cast<unsigned char *>(&caller);
    for (const Field &f : kFields)
        for (size_t b = f.offset; b < f.offset + f.size; ++b) cb[b] = bytes_of(d)[b] ^ 0x5a;
    for (size_t size = 0; size <= sizeof(evoreg_config); ++size) {
        evoreg_config out;
        memset(&out, 0, sizeof out);
        config_over_defaults(&caller, size, sw, sh, tw, th, &out);
        const evoreg_config ds = defaults_for(d, size);
        // What the copy holds: the caller's bytes over the defaults, and a
        // budget of 0 (the defaults' where the size ends before it) the
        // library's choice for the copy's angle range (validate.h).
        evoreg_config expect = ds;
        memcpy(&expect, &caller, size);
        expect.budget = budget_of(expect);
        size_t nonzero_defaults_past = 0;
        bool field_start = false;
        for (const Field &f : kFields) {
            field_start |= f.offset == size;
            for (size_t b = f.offset; b < f.offset + f.size; ++b) {
                // The mask is the caller's whole or not at all (no part of
                // a pointer).
                const size_t mask_at = offsetof(evoreg_config, mask), mask_end = mask_at + sizeof(evoreg_image);
                const bool callers = b < size && !(b >= mask_at && b < mask_end && size < mask_end);
                const bool budget = b >= offsetof(evoreg_config, budget) &&
                                    b < offsetof(evoreg_config, budget) + sizeof expect.budget;
                const unsigned char want = budget ? bytes_of(expect)[b] : callers ? cb[b] : bytes_of(ds)[b];
                if (bytes_of(out)[b] != want)
                    fail_msg("size %zu: byte %zu of %s is 0x%02x, not 0x%02x", size, b - f.offset,
                             f.name, bytes_of(out)[b], want);
                nonzero_defaults_past += b >= size && bytes_of(ds)[b] != 0;
            }
        }
        if (field_start && size < EVOREG_CONFIG_SIZE_MIN) assert_true(nonzero_defaults_past > 0);
    }
    // The same, by name, for a caller whose config ends before the pyramid's
    // settings and the pixel budget.
    evoreg_config out;
    memset(&out, 0, sizeof out);
    config_over_defaults(&caller, offsetof(evoreg_config, preprocess), sw, sh, tw, th, &out);
    assert_int_equal(out.budget, d.budget ^ 0x5a5a5a5au);
    assert_int_equal(out.pyramid.min_side, 6);
    assert_int_equal(out.pyramid.candidates, 4);
    assert_int_equal(out.pixel_budget, uint64_t(4096) * sw * sh);
    assert_int_equal(out.workspace_limit, 0);
    assert_int_equal(out.certify, 0);
}

// copy_config() at the public sizes: the caller's bytes up to its size and
// nothing past it, whatever lies there (here a workspace limit of 1 byte
// and certify 7, which the library would refuse), the defaults instead.
// Sizes it does not take are refused before the images are looked at.
void copy_reads_up_to_the_size(void **) {
    const int32_t sw = 120, sh = 90, tw = 30, th = 20;
    evoreg_config d;
    assert_ok(evoreg_config_init(&d, sw, sh, tw, th));
    for (size_t size = EVOREG_CONFIG_SIZE_MIN; size <= sizeof(evoreg_config); ++size) {
        evoreg_config caller;
        assert_ok(evoreg_config_init(&caller, 300, 300, tw, th));
        caller.size = uint32_t(size);
        caller.budget = 77;
        caller.workspace_limit = 1;
        caller.certify = 7;
        const unsigned char *cb = bytes_of(caller);
        evoreg_config out;
        assert_ok(copy_config(&caller, sw, sh, tw, th, &out));
        assert_int_equal(out.size, size);
        assert_int_equal(out.budget, 77);
        assert_int_equal(out.pixel_budget, uint64_t(4096) * 300 * 300);
        const evoreg_config ds = defaults_for(d, size);
        for (const Field &f : kFields)
            for (size_t b = f.offset; b < f.offset + f.size; ++b)
                assert_int_equal(bytes_of(out)[b], b < size ? cb[b] : bytes_of(ds)[b]);
        if (size == sizeof(evoreg_config)) {
            assert_int_equal(out.workspace_limit, 1);
            assert_int_equal(out.certify, 7);
        } else if (size <= offsetof(evoreg_config, workspace_limit)) {
            assert_int_equal(out.workspace_limit, 0);
            assert_int_equal(out.certify, 0);
        }
    }
    evoreg_config c = d, out;
    const uint32_t bad[] = {0, uint32_t(EVOREG_CONFIG_SIZE_MIN) - 1, uint32_t(sizeof(evoreg_config)) + 1};
    for (uint32_t size : bad) {
        c.size = size;
        assert_int_equal(copy_config(&c, sw, sh, tw, th, &out), EVOREG_ERR_CONFIG_SIZE);
        assert_int_equal(copy_config(&c, nullptr, nullptr, &out), EVOREG_ERR_CONFIG_SIZE);
    }
    c.size = uint32_t(sizeof(evoreg_config));
    assert_int_equal(copy_config(nullptr, sw, sh, tw, th, &out), EVOREG_ERR_NULL);
    assert_int_equal(copy_config(&c, 0, sh, tw, th, &out), EVOREG_ERR_IMAGE_SIZE);
    assert_int_equal(copy_config(&c, nullptr, nullptr, &out), EVOREG_ERR_NULL);
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(field_list_is_complete),
        cmocka_unit_test(defaults_are_config_init_s),
        cmocka_unit_test(tail_past_the_size_is_the_defaults),
        cmocka_unit_test(copy_reads_up_to_the_size),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
