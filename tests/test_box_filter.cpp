// The box filter (lib/kernels/box_filter.h), in both builds: every output
// pixel is its factor x factor block's mean, halves rounded up, partial
// blocks at the right and bottom dropped, for the factors with their own
// code (2, 3, 4) and the general one, on images of every remainder.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

extern "C" {
#include <cmocka.h>

#include "support.h"
}

#include "../lib/kernels/box_filter.h"

using namespace evoreg;

namespace {

void means_of_blocks(void **) {
    static uint8_t src[53 * 47], dst[53 * 47];
    uint64_t seed = 31;
    for (auto &v : src) v = uint8_t(test_rand(&seed));
    for (int32_t factor = 1; factor <= 16; ++factor)
        for (int32_t w = factor; w <= factor + 5; ++w)
            for (int32_t h = factor; h <= factor + 3; ++h) {
                const ImageView view{src, w, h, 53};  // rows 53 apart: a stride wider than w
                box_filter(view, factor, dst);
                const int32_t ow = w / factor, oh = h / factor;
                for (int32_t y = 0; y < oh; ++y)
                    for (int32_t x = 0; x < ow; ++x) {
                        uint32_t sum = 0;
                        for (int32_t j = 0; j < factor; ++j)
                            for (int32_t i = 0; i < factor; ++i)
                                sum += src[(y * factor + j) * 53 + x * factor + i];
                        const uint32_t n = uint32_t(factor * factor);
                        assert_int_equal(dst[y * ow + x], (2 * sum + n) / (2 * n));
                    }
            }
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(means_of_blocks),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
