// The turned footprint (issue 20's rotation: lib/common/angle.h,
// lib/kernels/turned.h), in both builds, which share its integers: the
// angle's cosine and sine against the C library's within 2 units of 2^-30,
// exact at quarter turns; at angle 0 the turned footprint is resample()'s
// (and resample_mask()'s) bit for bit, its box the footprint; at any angle
// its pixels are, against a reference in doubles, the pixels whose centres
// lie in the turned rectangle (but for centres within 1e-6 px of its edge)
// with the template's bilinear sample there (within one gray level), its
// box the least one, its count the pixels' area within the perimeter; a
// quarter turn of a square footprint moves resample()'s pixels, exactly;
// its rows' spans and totals bound its mask and sum its pixels, and
// turned_sums() from them are footprint_sums()' masked sums, exactly, and
// turned_sums_around()'s nine corners each turned_sums()'; the turned room
// keeps templates in lent scratch, in sets when it is large.
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <vector>

extern "C" {
#include <cmocka.h>

#include "support.h"
}

#include "../lib/common/angle.h"
#include "../lib/kernels/mask.h"
#include "../lib/kernels/resample.h"
#include "../lib/kernels/turned.h"
#include "../lib/objective/objective.h"
#include "../lib/objective/turned_objective.h"

using namespace evoreg;

namespace {

constexpr double kOne30 = 1073741824.0;

void cosine_and_sine(void **) {
    double worst = 0;
    for (int64_t a = -720 * 65536LL; a <= 720 * 65536LL; a += 977) {
        const Turn t = turn_of(a);
        const double rad = double(a) / 65536.0 * M_PI / 180.0;
        worst = fmax(worst, fabs(t.cos - cos(rad) * kOne30));
        worst = fmax(worst, fabs(t.sin - sin(rad) * kOne30));
        // Periodic in 360 degrees, odd and even as sine and cosine are.
        const Turn p = turn_of(a + 360 * 65536LL), n = turn_of(-a);
        assert_true(p.cos == t.cos && p.sin == t.sin);
        assert_true(n.cos == t.cos && n.sin == -t.sin);
    }
    assert_true(worst <= 2.0);
    const int32_t quarter[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    for (int q = -8; q <= 8; ++q) {
        const Turn t = turn_of(q * kQuarterQ16);
        const int k = ((q % 4) + 4) % 4;
        assert_int_equal(t.cos, quarter[k][0] * kTurnOne);
        assert_int_equal(t.sin, quarter[k][1] * kTurnOne);
    }
}

struct Template {
    std::vector<uint8_t> px, mask;
    ImageView view, mask_view;
};

Template make_template(int32_t w, int32_t h, uint64_t *rng) {
    Template t;
    t.px.resize(size_t(w) * size_t(h));
    t.mask.resize(t.px.size());
    for (auto &v : t.px) v = uint8_t(test_rand(rng));
    for (auto &v : t.mask) v = uint8_t(test_rand_range(rng, 0, 5) != 0);
    t.view = ImageView{t.px.data(), w, h, size_t(w)};
    t.mask_view = ImageView{t.mask.data(), w, h, size_t(w)};
    return t;
}

void angle_zero_is_resample(void **) {
    uint64_t rng = 2020;
    for (int k = 0; k < 60; ++k) {
        const int32_t tw = test_rand_range(&rng, 1, 40), th = test_rand_range(&rng, 1, 40);
        const int32_t fw = test_rand_range(&rng, 1, 90), fh = test_rand_range(&rng, 1, 90);
        const Template t = make_template(tw, th, &rng);
        const TurnedBox b = turned_box(fw, fh, turn_of(0));
        assert_true(b.ox == 0 && b.oy == 0 && b.w == fw && b.h == fh);
        const size_t area = size_t(fw) * size_t(fh);
        std::vector<uint8_t> turned(2 * area), plain(area), plain_mask(area);
        resample(t.view, plain.data(), fw, fh, size_t(fw));
        assert_int_equal(turned_resample(t.view, nullptr, fw, fh, turn_of(0), b, turned.data()), area);
        assert_memory_equal(turned.data(), plain.data(), area);
        for (size_t i = 0; i < area; ++i) assert_int_equal(turned[area + i], 1);
        // With a template mask: resample_mask()'s, the pixels it leaves out 0.
        resample_mask(t.mask_view, plain_mask.data(), fw, fh, size_t(fw));
        turned_resample(t.view, &t.mask_view, fw, fh, turn_of(0), b, turned.data());
        for (size_t i = 0; i < area; ++i) {
            assert_int_equal(turned[area + i], plain_mask[i]);
            assert_int_equal(turned[i], plain_mask[i] ? plain[i] : 0);
        }
    }
}

// Bytes that end just before a page that may not be read (Linux): a
// vector kernel that reads past them faults.
struct GuardedBytes {
    uint8_t *map = nullptr, *bytes = nullptr;
    size_t mapped = 0;
    explicit GuardedBytes(size_t n) {
        const size_t page = size_t(sysconf(_SC_PAGESIZE));
        mapped = (n + page - 1) / page * page + page;
        map = static_cast<uint8_t *>(mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0));
        assert_true(map != MAP_FAILED);
        assert_int_equal(mprotect(map + mapped - page, page, PROT_NONE), 0);
        bytes = map + (mapped - page - n);
    }
    ~GuardedBytes() { munmap(map, mapped); }
    GuardedBytes(const GuardedBytes &) = delete;
    GuardedBytes &operator=(const GuardedBytes &) = delete;
};

// A template of random pixels whose last one ends a GuardedBytes.
struct GuardedTemplate {
    GuardedBytes buffer;
    ImageView view;
    GuardedTemplate(int32_t w, int32_t h, size_t stride, uint64_t *rng)
        : buffer((size_t(h) - 1) * stride + size_t(w)) {
        for (size_t i = 0; i < (size_t(h) - 1) * stride + size_t(w); ++i) buffer.bytes[i] = uint8_t(test_rand(rng));
        view = ImageView{buffer.bytes, w, h, stride};
    }
};

// turned_resample() with the CPU's vector code (AVX2 on an x86-64 CPU that
// has it) is its loop without it (vectors false), which every other build
// runs, byte for byte, with its spans, totals and count: templates from 2 x 2
// (the vectors' reach past a tap's pair at the last rows and columns) to
// 90 x 90, strides with padding, at any angle and size, reading nothing
// past the template's last pixel.
void vectors_are_the_loop(void **) {
    uint64_t rng = 4040;
    for (int k = 0; k < 300; ++k) {
        const int32_t tw = test_rand_range(&rng, 2, 90), th = test_rand_range(&rng, 2, 90);
        const size_t stride = size_t(tw) + size_t(k % 3 == 0 ? test_rand_range(&rng, 0, 7) : 0);
        const GuardedTemplate t(tw, th, stride, &rng);
        const int32_t fw = test_rand_range(&rng, 1, 200), fh = test_rand_range(&rng, 1, 200);
        const Turn turn = turn_of(int64_t(test_rand_range(&rng, -180 * 65536, 180 * 65536)));
        const TurnedBox b = turned_box(fw, fh, turn);
        const size_t area = size_t(b.w) * size_t(b.h);
        std::vector<uint8_t> fast(2 * area), slow(2 * area);
        std::vector<TurnedSpan> fast_spans(size_t(b.h)), slow_spans(size_t(b.h));
        TurnedTotals ft, st;
        const uint64_t nf = turned_resample(t.view, nullptr, fw, fh, turn, b, fast.data(), fast_spans.data(), &ft);
        const uint64_t ns = turned_resample(t.view, nullptr, fw, fh, turn, b, slow.data(), slow_spans.data(), &st, false);
        assert_int_equal(nf, ns);
        assert_memory_equal(fast.data(), slow.data(), fast.size());
        for (size_t j = 0; j < size_t(b.h); ++j) {
            assert_int_equal(fast_spans[j].i0, slow_spans[j].i0);
            assert_int_equal(fast_spans[j].i1, slow_spans[j].i1);
        }
        assert_true(ft.n == st.n && ft.st == st.st && ft.stt == st.stt);
    }
}

// resample.h's rule in doubles at a footprint coordinate p (pixels from
// the footprint's left edge; (i + 0.5) at angle 0), m source pixels, n
// footprint pixels: the source position in 1/256.
double source_position(double p, int32_t m, int32_t n) {
    double uq = floor(p * 2.0 * m * 256.0 / (2.0 * n) + 0.5) - 128.0;
    return fmin(fmax(uq, 0.0), (m - 1) * 256.0);
}

// turned_resample() of template t (tw x th) onto fw x fh turned by a16
// (Q16.16 degrees) against the rule in doubles: every pixel of a margin
// around the box in or out as the turned rectangle says (those within
// 1e-6 of its edge counted in *edge, not judged), each inside within a
// gray level of the bilinear sample; *compared counts them. Returns the
// pixels turned_resample() counted.
uint64_t check_against_doubles(const Template &t, int32_t tw, int32_t th, int32_t fw, int32_t fh,
                               int64_t a16, int k, uint64_t *compared, uint64_t *edge) {
    const Turn turn = turn_of(a16);
    const TurnedBox b = turned_box(fw, fh, turn);
    std::vector<uint8_t> out(2 * size_t(b.w) * size_t(b.h));
    const uint64_t n = turned_resample(t.view, nullptr, fw, fh, turn, b, out.data());
    const double rad = double(a16) / 65536.0 * M_PI / 180.0, c = cos(rad), s = sin(rad);
    // Every pixel of a margin around the box: the box holds all those
    // inside, and each of its rows and columns one at least.
    const int32_t margin = 3;
    std::vector<int> row_hit(size_t(b.h), 0), col_hit(size_t(b.w), 0);
    for (int32_t j = b.oy - margin; j < b.oy + b.h + margin; ++j)
        for (int32_t i = b.ox - margin; i < b.ox + b.w + margin; ++i) {
            const double dx = i + 0.5 - fw / 2.0, dy = j + 0.5 - fh / 2.0;
            const double u = c * dx + s * dy, v = -s * dx + c * dy;
            const double gap = fmin(fmin(fabs(u - fw / 2.0), fabs(u + fw / 2.0)),
                                    fmin(fabs(v - fh / 2.0), fabs(v + fh / 2.0)));
            const bool in = u >= -fw / 2.0 && u < fw / 2.0 && v >= -fh / 2.0 && v < fh / 2.0;
            const bool in_box = i >= b.ox && i < b.ox + b.w && j >= b.oy && j < b.oy + b.h;
            const size_t at = in_box ? size_t(j - b.oy) * size_t(b.w) + size_t(i - b.ox) : 0;
            const bool got = in_box && out[size_t(b.w) * size_t(b.h) + at] != 0;
            if (gap < 1e-6) {
                ++*edge;
                continue;
            }
            if (in != got)
                fail_msg("case %d: %dx%d turned %.4f deg, pixel (%d, %d): inside %d, got %d", k, fw, fh,
                         double(a16) / 65536.0, i, j, int(in), int(got));
            if (!in) continue;
            row_hit[size_t(j - b.oy)] = col_hit[size_t(i - b.ox)] = 1;
            const double xq = source_position(u + fw / 2.0, tw, fw), yq = source_position(v + fh / 2.0, th, fh);
            const int32_t x0 = int32_t(xq) >> 8, y0 = int32_t(yq) >> 8;
            const double fx = fmod(xq, 256.0) / 256.0, fy = fmod(yq, 256.0) / 256.0;
            const int32_t x1 = x0 + 1 < tw ? x0 + 1 : x0, y1 = y0 + 1 < th ? y0 + 1 : y0;
            const auto px = [&](int32_t x, int32_t y) { return double(t.px[size_t(y) * size_t(tw) + size_t(x)]); };
            const double want = px(x0, y0) * (1 - fx) * (1 - fy) + px(x1, y0) * fx * (1 - fy) +
                                px(x0, y1) * (1 - fx) * fy + px(x1, y1) * fx * fy;
            // The Q32 walk may put the 1/256 position a step off the
            // doubles' where they round at a step: a gray level at most.
            if (fabs(out[at] - want) > 1.0 + 255.0 / 256.0)
                fail_msg("case %d: pixel (%d, %d) is %d, the reference %.2f", k, i, j, out[at], want);
            ++*compared;
        }
    for (int32_t j = 0; j < b.h; ++j) assert_int_equal(row_hit[size_t(j)], 1);
    for (int32_t i = 0; i < b.w; ++i) assert_int_equal(col_hit[size_t(i)], 1);
    return n;
}

void turned_matches_doubles(void **) {
    uint64_t rng = 77;
    uint64_t compared = 0, edge = 0;
    for (int k = 0; k < 80; ++k) {
        const int32_t tw = test_rand_range(&rng, 2, 30), th = test_rand_range(&rng, 2, 30);
        const int32_t fw = test_rand_range(&rng, 1, 70), fh = test_rand_range(&rng, 1, 70);
        const int64_t a16 = int64_t(test_rand(&rng) % (720u << 16)) - (360 << 16);
        const Template t = make_template(tw, th, &rng);
        const uint64_t n = check_against_doubles(t, tw, th, fw, fh, a16, k, &compared, &edge);
        // The pixels' area: fw fh within the perimeter's pixels.
        assert_true(fabs(double(n) - double(fw) * fh) <= 2.0 * (fw + fh) + 4.0);
    }
    assert_true(compared > 50000);
    assert_true(edge * 1000 < compared);
}

// Sides far past any scene of the benchmarks, where a row's first source
// position (footprint coordinate times the template's width) passes 2^63
// and is taken in 128 bits: the same rule as for small ones.
void large_turned_matches_doubles(void **) {
    uint64_t rng = 4242;
    uint64_t compared = 0, edge = 0;
    const int32_t sides[][4] = {{20000, 3, 20000, 4}, {3, 20000, 5, 30000}, {32767, 2, 32767, 2}};
    for (int k = 0; k < 3; ++k) {
        const int32_t tw = sides[k][0], th = sides[k][1], fw = sides[k][2], fh = sides[k][3];
        const Template t = make_template(tw, th, &rng);
        for (const int64_t a16 : {int64_t(0), int64_t(19661), int64_t(-45875)})  // 0, 0.3, -0.7 degrees
            check_against_doubles(t, tw, th, fw, fh, a16, k, &compared, &edge);
    }
    assert_true(compared > 100000);
}

// f, a room's turned template of t on fw x fh at angle, is turned_resample()'s.
void assert_made(const Template &t, const TurnedFootprint *f, int32_t fw, int32_t fh, int32_t angle) {
    const Turn turn = turn_of(angle);
    const TurnedBox b = turned_box(fw, fh, turn);
    std::vector<uint8_t> want(2 * size_t(b.w) * size_t(b.h));
    turned_resample(t.view, nullptr, fw, fh, turn, b, want.data());
    assert_true(f != nullptr && f->box.w == b.w && f->box.h == b.h);
    assert_memory_equal(f->pixels, want.data(), want.size());
}

// TurnedRoom::lend(): scratch lent to a room of two slots holds three
// more, so that the first of five turned templates asked for in turn is
// still there (the same footprint, not made anew) where two slots alone
// made it again; every footprint the room returns, lent or not, and after
// give_back(), is turned_resample()'s.
void room_keeps_lent_slots(void **) {
    uint64_t rng = 31;
    const Template t = make_template(20, 14, &rng);
    const int32_t fw = 30, fh = 21;
    const size_t own = turned_room_bytes(fw, fh) - kTurnedRecordBytes;
    alignas(16) static uint8_t bytes[2 * 4096], scratch[3 * (4096 + 128) + 16];
    assert_true(2 * own <= sizeof bytes);
    TurnedRoom::Slot slots[2];
    const auto same_as_made = [&](const TurnedFootprint *f, int32_t angle) { assert_made(t, f, fw, fh, angle); };
    const int32_t angles[5] = {3 << 16, 17 << 16, -40 << 16, 101 << 16, -150 << 16};
    for (int lent = 0; lent <= 1; ++lent) {
        TurnedRoom room;
        room.set(slots, bytes, own, own, 2);
        if (lent) room.lend(scratch, sizeof scratch);
        const TurnedFootprint *first = room.get(t.view, nullptr, fw, fh, angles[0]);
        same_as_made(first, angles[0]);
        for (int k = 1; k < 5; ++k) same_as_made(room.get(t.view, nullptr, fw, fh, angles[k]), angles[k]);
        const TurnedFootprint *again = room.get(t.view, nullptr, fw, fh, angles[0]);
        same_as_made(again, angles[0]);
        if (lent)
            assert_ptr_equal(again, first);
        else
            assert_ptr_not_equal(again, first);
        room.give_back();
        for (int k = 0; k < 5; ++k) same_as_made(room.get(t.view, nullptr, fw, fh, angles[k]), angles[k]);
    }
    // Scratch too small for a slot lends nothing: the room is as it was.
    TurnedRoom room;
    room.set(slots, bytes, own, own, 2);
    room.lend(scratch, 2 * sizeof(TurnedRoom::Slot) + 16);
    const TurnedFootprint *first = room.get(t.view, nullptr, fw, fh, angles[0]);
    for (int k = 1; k < 3; ++k) room.get(t.view, nullptr, fw, fh, angles[k]);
    const TurnedFootprint *again = room.get(t.view, nullptr, fw, fh, angles[0]);
    assert_ptr_not_equal(again, first);
    same_as_made(again, angles[0]);
    room.give_back();
}

// Scratch lent in sets (more than TurnedRoom::kWays slots of slot_bytes):
// sixteen small templates asked for in turn are all kept, each found again
// where it was made, though the room's own two slots would keep two; one
// too large for the lent slots is made in the room's own, and found there
// again after the small ones; every footprint is turned_resample()'s, lent
// or after give_back().
void room_lends_sets(void **) {
    uint64_t rng = 57;
    const Template t = make_template(20, 14, &rng);
    const int32_t big_w = 30, big_h = 21, small_w = 6, small_h = 5;
    const size_t own = turned_room_bytes(big_w, big_h) - kTurnedRecordBytes;
    const size_t small = turned_room_bytes(small_w, small_h) - kTurnedRecordBytes;
    // 32 KB: about 70 small slots (sets of kWays), or 9 of the own slots' size.
    alignas(16) static uint8_t bytes[2 * 4096], scratch[1 << 15];
    assert_true(2 * own <= sizeof bytes);
    TurnedRoom::Slot slots[2];
    TurnedRoom room;
    room.set(slots, bytes, own, own, 2);
    room.lend(scratch, sizeof scratch, small);
    const auto in_scratch = [&](const TurnedFootprint *f) {
        return f->pixels >= scratch && f->pixels < scratch + sizeof scratch;
    };
    // The small templates' angles: 1, 8, 15, ... degrees.
    const auto small_angle = [](uint32_t k) { return int32_t(k * 7 + 1) << 16; };
    const int32_t big_angle = 23 << 16;
    const TurnedFootprint *big = room.get(t.view, nullptr, big_w, big_h, big_angle);
    assert_made(t, big, big_w, big_h, big_angle);
    assert_false(in_scratch(big));
    const TurnedFootprint *made[TurnedRoom::kWays];
    for (uint32_t k = 0; k < TurnedRoom::kWays; ++k) {
        made[k] = room.get(t.view, nullptr, small_w, small_h, small_angle(k));
        assert_made(t, made[k], small_w, small_h, small_angle(k));
        assert_true(in_scratch(made[k]));
    }
    for (uint32_t k = 0; k < TurnedRoom::kWays; ++k)
        assert_ptr_equal(room.get(t.view, nullptr, small_w, small_h, small_angle(k)), made[k]);
    assert_ptr_equal(room.get(t.view, nullptr, big_w, big_h, big_angle), big);
    room.give_back();
    for (uint32_t k = 0; k < TurnedRoom::kWays; k += 5) {
        const TurnedFootprint *f = room.get(t.view, nullptr, small_w, small_h, small_angle(k));
        assert_made(t, f, small_w, small_h, small_angle(k));
        assert_false(in_scratch(f));
    }
}

// A quarter turn (clockwise on screen) of a square footprint: template
// pixel (col i, row j) of resample()'s goes to (fw - 1 - j, i).
void quarter_turn_moves_pixels(void **) {
    uint64_t rng = 9;
    for (int k = 0; k < 20; ++k) {
        const int32_t tw = test_rand_range(&rng, 1, 30), th = test_rand_range(&rng, 1, 30);
        const int32_t f = test_rand_range(&rng, 1, 50);
        const Template t = make_template(tw, th, &rng);
        std::vector<uint8_t> plain(size_t(f) * size_t(f)), turned(2 * plain.size());
        resample(t.view, plain.data(), f, f, size_t(f));
        const Turn q = turn_of(kQuarterQ16);
        const TurnedBox b = turned_box(f, f, q);
        assert_true(b.ox == 0 && b.oy == 0 && b.w == f && b.h == f);
        assert_int_equal(turned_resample(t.view, nullptr, f, f, q, b, turned.data()), plain.size());
        for (int32_t j = 0; j < f; ++j)
            for (int32_t i = 0; i < f; ++i)
                assert_int_equal(turned[size_t(i) * size_t(f) + size_t(f - 1 - j)], plain[size_t(j) * size_t(f) + size_t(i)]);
    }
}

// The geometry before the pixels: turned_spans() is turned_resample()'s
// spans and count; turned_block_sum() over squares wholly inside the
// footprint (templates small and large, up- and downscaled, edge taps
// included, runs of interior pixels short and long) the sum of
// turned_resample()'s pixels there, with the vector code and without.
// t resampled onto fw x fh turned by turn (*out, its spans *made), and
// turned_spans() of the same the same spans and count.
void resample_and_match_spans(const Template &t, int32_t fw, int32_t fh, Turn turn, const TurnedBox &b,
                              std::vector<uint8_t> *out, std::vector<TurnedSpan> *made) {
    out->assign(2 * size_t(b.w) * size_t(b.h), 0);
    made->assign(size_t(b.h), TurnedSpan{0, 0});
    std::vector<TurnedSpan> geometry(size_t(b.h));
    const uint64_t n = turned_resample(t.view, nullptr, fw, fh, turn, b, out->data(), made->data());
    assert_true(turned_spans(fw, fh, turn, b, geometry.data()) == n);
    for (int32_t j = 0; j < b.h; ++j) {
        assert_int_equal(geometry[size_t(j)].i0, (*made)[size_t(j)].i0);
        assert_int_equal(geometry[size_t(j)].i1, (*made)[size_t(j)].i1);
    }
}

void spans_and_block_sums_before_the_pixels(void **) {
    uint64_t rng = 977;
    int blocks = 0, large = 0;
    for (int k = 0; k < 80; ++k) {
        const int32_t tw = test_rand_range(&rng, 1, 90), th = test_rand_range(&rng, 1, 90);
        const int32_t most = k % 2 != 0 ? 220 : 120;
        const int32_t fw = test_rand_range(&rng, 4, most), fh = test_rand_range(&rng, 4, most);
        const int64_t a16 = int64_t(test_rand(&rng) % (720u << 16)) - (360 << 16);
        const Template t = make_template(tw, th, &rng);
        const Turn turn = turn_of(k % 10 == 1 ? 0 : a16);
        const TurnedBox b = turned_box(fw, fh, turn);
        std::vector<uint8_t> out;
        std::vector<TurnedSpan> made;
        resample_and_match_spans(t, fw, fh, turn, b, &out, &made);
        for (int tries = 0; tries < 40; ++tries) {
            // Small squares, and large ones (runs past a chunk of 64 and
            // the vector code's eight).
            const int32_t side = tries % 4 == 0 ? test_rand_range(&rng, 40, 110) : test_rand_range(&rng, 1, 12);
            if (side > b.h) continue;
            const int32_t j0 = test_rand_range(&rng, 0, b.h - side);
            int32_t i0 = made[size_t(j0)].i0, i1 = made[size_t(j0)].i1;
            for (int32_t r = 1; r < side; ++r)
                i0 = std::max(i0, made[size_t(j0 + r)].i0), i1 = std::min(i1, made[size_t(j0 + r)].i1);
            if (i0 + side > i1) continue;
            const int32_t x0 = test_rand_range(&rng, i0, i1 - side);
            uint64_t want = 0;
            for (int32_t j = j0; j < j0 + side; ++j)
                for (int32_t i = x0; i < x0 + side; ++i) want += out[size_t(j) * size_t(b.w) + size_t(i)];
            assert_true(turned_block_sum(t.view, fw, fh, turn, b, x0, j0, side) == want);
            assert_true(turned_block_sum(t.view, fw, fh, turn, b, x0, j0, side, false) == want);
            ++blocks, large += side > 64;
        }
    }
    assert_true(blocks > 1000 && large > 50);
    // The spans alone over many more sizes and angles (turned_spans()
    // carries each row's bounds from the last's), the quarter turns among
    // them.
    const Template one = make_template(3, 2, &rng);
    for (int k = 0; k < 1500; ++k) {
        const int32_t fw = test_rand_range(&rng, 1, 300), fh = test_rand_range(&rng, 1, 300);
        const int64_t a16 = k % 50 == 0 ? int64_t(k % 4) * (90 << 16) - (180 << 16)
                                        : int64_t(test_rand(&rng) % (720u << 16)) - (360 << 16);
        std::vector<uint8_t> out;
        std::vector<TurnedSpan> made;
        resample_and_match_spans(one, fw, fh, turn_of(a16), turned_box(fw, fh, turn_of(a16)), &out, &made);
    }
}

// turned_resample()'s spans and totals, and turned_sums() from them: each
// row's mask within its span (all of it without a template mask), the
// totals the mask's count and the sums of the pixels it keeps, and at
// positions inside the scene, across each of its edges and outside it the
// sums footprint_sums() makes of the box's pixels and mask, field by field;
// turned_sums_around() there turned_sums() at each of the nine corners.
bool same_sums(const FootprintSums &a, const FootprintSums &b) {
    return a.n_in == b.n_in && a.n_out == b.n_out && a.ssd == b.ssd && a.sa == b.sa && a.saa == b.saa &&
           a.st == b.st && a.stt == b.stt;
}

void turned_sums_are_masked_sums(void **) {
    uint64_t rng = 4242;
    for (int k = 0; k < 120; ++k) {
        const int32_t tw = test_rand_range(&rng, 1, 30), th = test_rand_range(&rng, 1, 30);
        const int32_t fw = test_rand_range(&rng, 1, 60), fh = test_rand_range(&rng, 1, 60);
        const int64_t a16 = int64_t(test_rand(&rng) % (720u << 16)) - (360 << 16);
        const bool masked = k % 3 == 0;
        const Template t = make_template(tw, th, &rng);
        const Turn turn = turn_of(k % 10 == 1 ? 0 : a16);
        const TurnedBox b = turned_box(fw, fh, turn);
        const size_t area = size_t(b.w) * size_t(b.h);
        // The planes and the scene end before a page that may not be read:
        // the kernels' vectors read nothing past either.
        GuardedBytes planes(2 * area);
        uint8_t *const out = planes.bytes;
        std::vector<TurnedSpan> spans(size_t(b.h));
        TurnedTotals totals;
        const uint64_t n = turned_resample(t.view, masked ? &t.mask_view : nullptr, fw, fh, turn, b,
                                           out, spans.data(), &totals);
        uint64_t count = 0, st = 0, stt = 0;
        for (int32_t j = 0; j < b.h; ++j) {
            const TurnedSpan sp = spans[size_t(j)];
            assert_true(0 <= sp.i0 && sp.i0 <= sp.i1 && sp.i1 <= b.w);
            for (int32_t i = 0; i < b.w; ++i) {
                const size_t at = size_t(j) * size_t(b.w) + size_t(i);
                const bool in_span = i >= sp.i0 && i < sp.i1;
                if (out[area + at] != 0) {
                    assert_true(in_span);
                    ++count, st += out[at], stt += uint64_t(out[at]) * out[at];
                } else {
                    assert_true(masked || !in_span);
                    assert_int_equal(out[at], 0);
                }
            }
        }
        assert_true(n == count && totals.n == count && totals.st == st && totals.stt == stt);
        const TurnedFootprint f = {b, out, spans.data(), totals, masked};
        const int32_t sw = test_rand_range(&rng, 1, 90), sh = test_rand_range(&rng, 1, 90);
        GuardedBytes scene_px(size_t(sw) * size_t(sh));
        for (size_t i = 0; i < size_t(sw) * size_t(sh); ++i) scene_px.bytes[i] = uint8_t(test_rand(&rng));
        const ImageView scene = {scene_px.bytes, sw, sh, size_t(sw)};
        for (int p = 0; p < 40; ++p) {
            const int32_t x = test_rand_range(&rng, -b.w - 2, sw + 2);
            const int32_t y = test_rand_range(&rng, -b.h - 2, sh + 2);
            for (int moments = 0; moments < 2; ++moments) {
                const FootprintSums want =
                    footprint_sums(scene, out, b.w, b.h, x, y, moments != 0, true);
                const FootprintSums got = turned_sums(scene, f, x, y, moments != 0);
                if (!same_sums(got, want))
                    fail_msg(
                        "case %d: %dx%d box in %dx%d at (%d, %d), moments %d: n_in %llu / %llu, "
                        "ssd %llu / %llu",
                        k, b.w, b.h, sw, sh, x, y, moments, (unsigned long long)got.n_in,
                        (unsigned long long)want.n_in, (unsigned long long)got.ssd,
                        (unsigned long long)want.ssd);
                // The nine corners around at once: each corner's own sums.
                FootprintSums around[9];
                turned_sums_around(scene, f, x, y, moments != 0, around);
                for (int32_t c = 0; c < 9; ++c) {
                    const FootprintSums one = turned_sums(scene, f, x + c % 3 - 1, y + c / 3 - 1, moments != 0);
                    const FootprintSums &a = around[c];
                    if (!same_sums(a, one))
                        fail_msg("case %d: %dx%d box in %dx%d around (%d, %d), corner %d, moments %d: ssd "
                                 "%llu / %llu, saa %llu / %llu",
                                 k, b.w, b.h, sw, sh, x, y, c, moments, (unsigned long long)a.ssd,
                                 (unsigned long long)one.ssd, (unsigned long long)a.saa,
                                 (unsigned long long)one.saa);
                }
            }
        }
    }
}

// turned_sums() and turned_sums_around() on footprints whose boxes hold
// more than the 16,000 blocks of sixteen a vector lane may add before it is
// emptied (SpanLanes::kBlocks), over a bright scene, whose squares fill
// 2^32 within 66,000 pixels: each corner's sums footprint_sums()' exactly,
// with every box inside the scene (the nine corners' kernel) and at its
// sides (nine single passes). (The lanes' sum in 32 bits, which both
// kernels had, gave the squares modulo 2^32 here.)
void sums_of_large_footprints(void **) {
    uint64_t rng = 777;
    const Template t = make_template(37, 29, &rng);
    const int32_t sw = 820, sh = 700;
    std::vector<uint8_t> scene_px(size_t(sw) * size_t(sh));
    for (auto &v : scene_px) v = uint8_t(test_rand_range(&rng, 200, 255));
    const ImageView scene = {scene_px.data(), sw, sh, size_t(sw)};
    const int64_t angles[] = {0, 30 << 16, -(135 << 16) + 4321};
    for (int64_t a16 : angles) {
        const Turn turn = turn_of(a16);
        const int32_t fw = 600, fh = 420;
        const TurnedBox b = turned_box(fw, fh, turn);
        const size_t area = size_t(b.w) * size_t(b.h);
        std::vector<uint8_t> out(2 * area + 16);
        std::vector<TurnedSpan> spans(size_t(b.h));
        TurnedTotals totals;
        turned_resample(t.view, nullptr, fw, fh, turn, b, out.data(), spans.data(), &totals);
        // Enough blocks for a flush at each corner: every span at least one.
        assert_true(uint64_t(b.h) + totals.n / 16 > 16000);
        const TurnedFootprint f = {b, out.data(), spans.data(), totals, false};
        const int32_t xs[] = {1, (sw - b.w) / 2, 0}, ys[] = {1, (sh - b.h) / 2, sh - b.h};
        for (int p = 0; p < 3; ++p) {
            if (xs[p] > sw - b.w - 1 || ys[p] > sh - b.h) continue;
            for (int moments = 0; moments < 2; ++moments) {
                FootprintSums around[9];
                turned_sums_around(scene, f, xs[p], ys[p], moments != 0, around);
                for (int32_t c = 0; c < 9; ++c) {
                    const int32_t x = xs[p] + c % 3 - 1, y = ys[p] + c / 3 - 1;
                    const FootprintSums one = turned_sums(scene, f, x, y, moments != 0);
                    assert_true(same_sums(one, footprint_sums(scene, out.data(), b.w, b.h, x, y, moments != 0, true)));
                    if (!same_sums(around[c], one))
                        fail_msg("angle %lld, %dx%d box at (%d, %d), corner %d, moments %d: ssd %llu / %llu, saa %llu / "
                                 "%llu, sa %llu / %llu, n %llu / %llu",
                                 (long long)a16, b.w, b.h, xs[p], ys[p], c, moments, (unsigned long long)around[c].ssd,
                                 (unsigned long long)one.ssd, (unsigned long long)around[c].saa,
                                 (unsigned long long)one.saa, (unsigned long long)around[c].sa,
                                 (unsigned long long)one.sa, (unsigned long long)around[c].n_in,
                                 (unsigned long long)one.n_in);
                }
            }
        }
    }
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cosine_and_sine),
        cmocka_unit_test(angle_zero_is_resample),
        cmocka_unit_test(turned_matches_doubles),
        cmocka_unit_test(large_turned_matches_doubles),
        cmocka_unit_test(vectors_are_the_loop),
        cmocka_unit_test(quarter_turn_moves_pixels),
        cmocka_unit_test(room_keeps_lent_slots),
        cmocka_unit_test(room_lends_sets),
        cmocka_unit_test(spans_and_block_sums_before_the_pixels),
        cmocka_unit_test(turned_sums_are_masked_sums),
        cmocka_unit_test(sums_of_large_footprints),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
