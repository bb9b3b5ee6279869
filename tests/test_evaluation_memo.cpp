// The evaluation memo (lib/objective/evaluation_memo.h), in both builds: it answers
// what it was told, forgets nothing between its fresh starts, and under an
// objective gives what the objective computes, field for field.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

extern "C" {
#include <cmocka.h>

#include "support.h"
}

#include "../lib/objective/evaluation_memo.h"
#include "../lib/objective/footprint_cache.h"
#include "../lib/objective/objective.h"
#include "../lib/common/workspace.h"

using namespace evoreg;

namespace {

// The memo against a list of everything it was told: whatever it answers
// is what it was told for that pose, and between two of its fresh starts
// it forgets nothing (a table of 128 entries starts afresh at 96). Too small
// a region gives no table; a larger one the largest power of two that fits.
void memo_answers_what_it_was_told(void **) {
    alignas(16) static unsigned char region[EvaluationMemo::kMaxEntries * sizeof(MemoEntry) + 64];
    EvaluationMemo memo;
    memo.attach(region, EvaluationMemo::kMinEntries * sizeof(MemoEntry) - 1);
    assert_int_equal(memo.capacity(), 0);
    memo.insert(1, 2, 3, 4, value(5));
    value v;
    assert_false(memo.find(1, 2, 3, 4, &v));
    memo.attach(region, sizeof region);
    assert_int_equal(memo.capacity(), EvaluationMemo::kMaxEntries);
    memo.attach(region, 200 * sizeof(MemoEntry));
    assert_int_equal(memo.capacity(), 128);
    struct Told {
        int32_t x, y, fw, fh;
        value e;
    };
    static Told told[96];
    uint32_t n = 0;
    uint64_t seed = 17;
    for (int k = 0; k < 5000; ++k) {
        // Poses close together, as a descent asks for them; negative
        // corners included.
        const int32_t x = test_rand_range(&seed, -4, 4), y = test_rand_range(&seed, -4, 4);
        const int32_t fw = test_rand_range(&seed, 1, 3), fh = test_rand_range(&seed, 1, 2);
        uint32_t i = 0;
        while (i < n && !(told[i].x == x && told[i].y == y && told[i].fw == fw && told[i].fh == fh))
            ++i;
        value got;
        const bool found = memo.find(x, y, fw, fh, &got);
        if (i < n) {
            assert_true(found);  // nothing is lost between fresh starts
            assert_true(got == told[i].e);
            continue;
        }
        assert_false(found);
        if (n == 96) n = 0;  // the memo starts afresh with this one
        const value e = value_from_real(real_from_int(test_rand_range(&seed, 0, 30000)));
        memo.insert(x, y, fw, fh, e);
        told[n++] = Told{x, y, fw, fh, e};
    }
    memo.clear();
    assert_false(memo.find(told[0].x, told[0].y, told[0].fw, told[0].fh, &v));
    // A pose told twice keeps the first answer; no width (the mark of an
    // empty entry) is never kept; no region gives no table, whatever its
    // size.
    memo.insert(2, 3, 4, 5, value(7));
    memo.insert(2, 3, 4, 5, value(9));
    assert_true(memo.find(2, 3, 4, 5, &v));
    assert_true(v == value(7));
    memo.insert(2, 3, 0, 5, value(1));
    assert_false(memo.find(2, 3, 0, 5, &v));
    memo.attach(nullptr, sizeof region);
    assert_int_equal(memo.capacity(), 0);
    assert_false(memo.find(2, 3, 4, 5, &v));
    memo.clear();
}

void assert_same_evaluation(const Evaluation &a, const Evaluation &b) {
    assert_true(a.error == b.error);
    assert_int_equal(a.fw, b.fw);
    assert_int_equal(a.fh, b.fh);
    assert_int_equal(a.n_in, b.n_in);
    assert_int_equal(a.n_out, b.n_out);
}

// An objective with a memo gives what one without gives, field for field,
// for poses asked again and again, footprints clipped by every edge and
// missing the scene included; a repeated pose is answered from the memo
// without reading the images (a scene changed under it keeps the answer),
// and new images clear it.
void memo_serves_the_objective(void **) {
    uint64_t seed = 23;
    static uint8_t scene[64 * 48], tmpl[30 * 20];
    for (auto &v : scene) v = uint8_t(test_rand(&seed));
    for (auto &v : tmpl) v = uint8_t(test_rand(&seed));
    const ImageView sv{scene, 64, 48, 64}, tv{tmpl, 30, 20, 30};
    alignas(16) static unsigned char space[1 << 16], memo_room[256 * sizeof(MemoEntry)];
    Arena arena(space, sizeof space);
    FootprintCache cache;
    assert_true(cache.carve(arena, 4, 45 * 30, FootprintCache::pool_for(4, 45 * 30)));
    const ErrorTerms terms = ssd_terms(real(2));
    Objective plain(sv, tv, 0, terms, cache), remembering(sv, tv, 0, terms, cache);
    EvaluationMemo memo;
    memo.attach(memo_room, sizeof memo_room);
    remembering.set_memo(&memo);
    struct Pose {
        int32_t x, y, fw, fh;
    };
    Pose poses[60];
    for (Pose &p : poses)
        p = Pose{test_rand_range(&seed, -50, 70), test_rand_range(&seed, -35, 50),
                 test_rand_range(&seed, 25, 45), test_rand_range(&seed, 15, 30)};
    int clipped = 0, outside = 0;
    for (int k = 0; k < 1200; ++k) {
        const Pose &p = poses[test_rand_range(&seed, 0, 59)];
        const Evaluation a = plain.at(p.x, p.y, p.fw, p.fh), b = remembering.at(p.x, p.y, p.fw, p.fh);
        assert_same_evaluation(a, b);
        clipped += a.n_in != 0 && a.n_out != 0;
        outside += a.n_in == 0;
    }
    assert_true(clipped > 0 && outside > 0);
    const Evaluation before = remembering.at(10, 12, 30, 20);
    for (int32_t i = 0; i < 30; ++i) scene[12 * 64 + 10 + i] ^= 0x80;
    const Evaluation changed = plain.at(10, 12, 30, 20);
    assert_false(changed.error == before.error);
    assert_same_evaluation(remembering.at(10, 12, 30, 20), before);
    remembering.set_images(sv, tv);
    assert_same_evaluation(remembering.at(10, 12, 30, 20), changed);
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(memo_answers_what_it_was_told),
        cmocka_unit_test(memo_serves_the_objective),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
