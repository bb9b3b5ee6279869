// A footprint turned about its centre (issue 20's convention, evoreg.h):
// the template scaled to fw x fh as today and turned by the angle, a
// template pixel at offset (u, v) from the template's centre lying in the
// scene at the footprint's centre + s R(angle) (u, v), R(a) = [[cos a,
// -sin a], [sin a, cos a]] in pixel axes (x right, y down: positive angles
// turn clockwise on screen). The footprint's pixels are the scene pixels
// whose centres lie in the turned fw x fh rectangle; each takes the
// template's bilinear sample at its place in the unturned footprint, by
// resample.h's rule in the footprint's own axes. In integers in every
// build, from the angle's Q30 cosine and sine (common/angle.h).
//
// In half-pixel units from the footprint's centre, a scene pixel at
// offset (i, j) from the unturned footprint's corner (x, y) is at
// D = (2i + 1 - fw, 2j + 1 - fh), and at
//
//     U = cos Dx + sin Dy,   V = -sin Dx + cos Dy      (Q30)
//
// in the unturned footprint: inside when -fw <= U < fw and -fh <= V < fh
// (half-open: at angle 0, exactly columns 0..fw-1 and rows 0..fh-1). Its
// source position along x, as resample.h's with 2i + 1 replaced by the
// footprint coordinate P = U + fw (Q30), is in 1/256 of a source pixel
//
//     uq = floor(X / 2^32), clamped to [0, (m - 1) 2^8],
//
// m the template's width and n = fw (likewise y), where X is, at a row's
// first pixel inside, ceil((P m 2^9 + n 2^31) / n) - 2^39, exactly (the
// exact position P m 2^8 / (n 2^31) + 1/2 - 2^7 in Q32, rounded up), and
// grows a pixel right by ceil(dP m 2^9 / n), dP the step of P: a walk
// that lies within (1 + i) 2^-32 above the exact position at the row's
// i-th pixel, and so has its floor wherever the exact position is a
// multiple of 1 / 2n (a turn by a multiple of 90 degrees): there the
// turned footprint is resample()'s, bit for bit.
#ifndef EVOREG_TURNED_H
#define EVOREG_TURNED_H

#include <stddef.h>
#include <stdint.h>

#include "../common/angle.h"
#include "../common/image_view.h"
#include "sums.h"

namespace evoreg {

// The scene pixels of a turned footprint: the least box that holds them,
// at offset (ox, oy) from the unturned footprint's corner, w x h.
struct TurnedBox {
    int32_t ox, oy, w, h;
};

// The box of a fw x fh footprint turned by t (sides 1..EVOREG_MAX_DIMENSION).
TurnedBox turned_box(int32_t fw, int32_t fh, Turn t);

// A row of a turned footprint's box: the columns [i0, i1) whose pixels'
// centres lie in the turned rectangle (i0 == i1: none). The rectangle is
// convex, so they are one run a row.
struct TurnedSpan {
    int32_t i0, i1;
};

// The spans of a fw x fh footprint turned by t over its box (box.h of
// them), the rule turned_resample() makes them by, without its pixels;
// returns their pixels.
uint64_t turned_spans(int32_t fw, int32_t fh, Turn t, const TurnedBox &box, TurnedSpan *spans);

// The pixels of row k (column false) or column k (true) of the box, the
// same test as the spans' (one line's span, without the others).
int32_t turned_line_pixels(int32_t fw, int32_t fh, Turn t, const TurnedBox &box, bool column, int32_t k);

// The sum of turned_resample()'s pixels (no mask) over the side x side
// square at column i0, row j0 of the box, every pixel of it in the
// footprint, without the rest (the same pixels, bit for bit). vectors
// false: without the CPU's vector code (turned_resample()'s flag).
uint64_t turned_block_sum(const ImageView &tmpl, int32_t fw, int32_t fh, Turn t, const TurnedBox &box,
                          int32_t i0, int32_t j0, int32_t side, bool vectors = true);

// The template's side of a turned footprint: its pixels that count, their
// sum and their sum of squares (what footprint_sums() would add at every
// position where the box lies wholly inside the scene).
struct TurnedTotals {
    uint64_t n, st, stt;
};

// The turned footprint over its box: out holds box.w * box.h pixels, rows
// box.w apart, then as many mask bytes: 1 where the pixel's centre lies in
// the turned footprint and, with a template mask (mask not nullptr),
// every template pixel its sample weighs counts (mask.h's rule), else 0
// (and the pixel 0). Returns the pixels whose mask is 1. With spans (not
// nullptr, box.h of them) each row's span, with totals the template's
// side over the pixels whose mask is 1. vectors false: without the CPU's
// vector code (what a build without it runs), for the tests that hold the
// two alike, byte for byte.
uint64_t turned_resample(const ImageView &tmpl, const ImageView *mask, int32_t fw, int32_t fh,
                         Turn t, const TurnedBox &box, uint8_t *out, TurnedSpan *spans = nullptr,
                         TurnedTotals *totals = nullptr, bool vectors = true);

// A turned footprint as made once and read at many positions: its box,
// its pixels then mask over the box (turned_resample()'s out), its rows'
// spans and its totals; masked when a template mask may leave a pixel of
// a span out (else every pixel of a span counts).
struct TurnedFootprint {
    TurnedBox box;
    const uint8_t *pixels;
    const TurnedSpan *spans;
    TurnedTotals totals;
    bool masked;
};

// The sums of turned footprint f with its box's corner at (x, y) in the
// scene, the moments if asked: footprint_sums()' masked sums of its
// pixels and mask plane there (objective.h), exactly, from the spans
// alone, and with the template's side from f.totals where the box lies
// wholly inside the scene.
FootprintSums turned_sums(const ImageView &scene, const TurnedFootprint &f, int32_t x, int32_t y,
                          bool moments);

// turned_sums() at the nine corners (x + k % 3 - 1, y + k / 3 - 1), into
// sums[k], the same sums exactly: where all nine boxes lie inside the
// scene and no mask leaves pixels out, each row's span and template pixels
// read once for the nine (the turned search's sweep at the corners around
// each ranked place, and its steps' corners).
void turned_sums_around(const ImageView &scene, const TurnedFootprint &f, int32_t x, int32_t y,
                        bool moments, FootprintSums sums[9]);
// Whether turned_sums_around() has a kernel of its own here (x86-64's
// SSE2); elsewhere it is turned_sums() nine times, which a caller short of
// stack may make one at a time (the same sums).
#if defined(__x86_64__) && defined(__SSE2__)
#define EVOREG_TURNED_SSE2_ 1
#endif
#if defined(EVOREG_TURNED_SSE2_)
inline constexpr bool kNineAtOnce = true;
#else
inline constexpr bool kNineAtOnce = false;
#endif

}  // namespace evoreg

#endif
