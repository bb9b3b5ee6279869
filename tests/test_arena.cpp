// The workspace's allocator and size arithmetic (lib/common/workspace.h),
// in both builds: takes are 16-byte aligned and rounded up from any base,
// a take past the end or an overflowing count gets nothing and costs
// nothing, and the size helpers saturate at SIZE_MAX rather than wrap (the
// library refuses a workspace it cannot count).
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

extern "C" {
#include <cmocka.h>
}

#include "../lib/common/workspace.h"

using namespace evoreg;

namespace {

void sizes_round_and_saturate(void **) {
    assert_int_equal(round_up(0), 0);
    assert_int_equal(round_up(1), 16);
    assert_int_equal(round_up(16), 16);
    assert_int_equal(round_up(17), 32);
    assert_int_equal(checked_area(3, 5), 16);
    assert_int_equal(checked_area(0, SIZE_MAX), 0);
    assert_int_equal(checked_area(SIZE_MAX, 0), 0);
    assert_true(checked_area(SIZE_MAX / 2, 3) == SIZE_MAX);
    assert_true(checked_area((SIZE_MAX - kAlign) / 7 + 1, 7) == SIZE_MAX);
    assert_true(checked_area((SIZE_MAX - kAlign) / 7, 7) <= SIZE_MAX - kAlign + 1);
    assert_int_equal(add_sizes(40, 2), 42);
    assert_true(add_sizes(SIZE_MAX - 2, 2) == SIZE_MAX);
    assert_true(add_sizes(SIZE_MAX - 2, 3) == SIZE_MAX);
    assert_true(add_sizes(3, SIZE_MAX) == SIZE_MAX);
}

alignas(16) unsigned char memory[256];

void takes_are_aligned_from_any_base(void **) {
    for (size_t offset = 0; offset < kAlign; ++offset) {
        Arena a(memory + offset, 100);
        const size_t slack = (kAlign - offset) % kAlign;
        assert_int_equal(a.remaining(), 100 - slack);
        unsigned char *p = static_cast<unsigned char *>(a.take(1));
        assert_non_null(p);
        assert_int_equal(reinterpret_cast<uintptr_t>(p) % kAlign, 0);
        assert_ptr_equal(p, memory + offset + slack);
        assert_int_equal(a.used(), 16);
        unsigned char *q = static_cast<unsigned char *>(a.take(17));
        assert_ptr_equal(q, p + 16);
        assert_ptr_equal(a.at(16), q);
        assert_int_equal(a.used(), 48);
    }
}

void short_or_missing_memory_gives_nothing(void **) {
    // A region shorter than its slack to the first boundary: nothing.
    Arena tiny(memory + 1, 10);
    assert_int_equal(tiny.remaining(), 0);
    assert_null(tiny.take(1));
    // No memory at all, whatever size is claimed.
    Arena none(nullptr, 1000);
    assert_int_equal(none.remaining(), 0);
    assert_null(none.take(0));
    // Past the end: refused, and nothing is consumed.
    Arena a(memory, 64);
    assert_non_null(a.take(40));
    assert_null(a.take(17));
    assert_int_equal(a.remaining(), 16);
    assert_null(a.take(SIZE_MAX));
    assert_null(a.take(SIZE_MAX - 3));
    assert_null(a.take_array<uint64_t>(SIZE_MAX / 4));
    assert_int_equal(a.remaining(), 16);
    uint32_t *last = a.take_array<uint32_t>(4);
    assert_non_null(last);
    assert_int_equal(a.remaining(), 0);
    assert_null(a.take(1));
    assert_non_null(a.take(0));  // nothing asked, nothing refused
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sizes_round_and_saturate),
        cmocka_unit_test(takes_are_aligned_from_any_base),
        cmocka_unit_test(short_or_missing_memory_gives_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
