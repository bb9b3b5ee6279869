// Bilinear pixel-centre resampling in integer arithmetic, the rule of the
// objective: footprint pixel (i, j) takes the template's bilinear sample at
// u = (i + 0.5) W / fw - 0.5, v = (j + 0.5) H / fh - 0.5, clamped to it.
//
// Destination pixel i of an axis of length n, from a source axis of length
// m, samples at u = (i + 0.5) * m / n - 0.5. In integers, with
// kFracBits = 8 fractional bits:
//
//     uq = round((2i + 1) * m * 2^8 / (2n)) - 2^7      (64-bit, halves up)
//     uq = clamp(uq, 0, (m - 1) * 2^8)
//     i0 = uq >> 8,  i1 = min(i0 + 1, m - 1),  f = uq & 255
//
// and a pixel is  (p00*(256-fx)*(256-fy) + p01*fx*(256-fy)
//                  + p10*(256-fx)*fy + p11*fx*fy + 2^15) >> 16,
// which stays below 2^24. The same integers in every build, so the resampled
// template is bit-identical in the float and the fixed-point library.
#ifndef EVOREG_RESAMPLE_H
#define EVOREG_RESAMPLE_H

#include <stddef.h>
#include <stdint.h>

#include "../common/image_view.h"

namespace evoreg {

constexpr int kFracBits = 8;

// One axis sample: the source index, the step to its neighbour (0 at the
// last source pixel) and the neighbour's weight in 1/256.
struct Tap {
    uint16_t i0;
    uint8_t step;
    uint8_t frac;
};

// The taps of destination indices 0, 1, 2, ... of an axis of dst_len from
// one of src_len (both 1..EVOREG_MAX_DIMENSION), in turn: the formula above
// without a division per tap. Its numerator (2i + 1) m 2^8 + n grows by
// 2 m 2^8 a step, so the quotient and the remainder by 2n step exactly, in
// 32 bits (m 2^9 < 2^24; remainders below 2^17).
class AxisTaps {
public:
    // Starting at destination index `first` (0..dst_len - 1): the quotient
    // and remainder stepped `first` times at once, in 32 bits (first * dr
    // < 2^15 * 2^16).
    AxisTaps(int32_t src_len, int32_t dst_len, int32_t first = 0)
        : den_(2u * static_cast<uint32_t>(dst_len)),
          last_(static_cast<uint32_t>(src_len - 1) << kFracBits),
          src_len_(static_cast<uint32_t>(src_len)) {
        const uint32_t m8 = static_cast<uint32_t>(src_len) << kFracBits;
        const uint32_t start = m8 + static_cast<uint32_t>(dst_len);
        dq_ = (2u * m8) / den_;
        dr_ = (2u * m8) % den_;
        const uint32_t k = static_cast<uint32_t>(first);
        const uint32_t r = start % den_ + k * dr_;
        q_ = start / den_ + k * dq_ + r / den_;
        r_ = r % den_;
    }

    Tap next() {
        const uint32_t uq = next_position();
        const uint32_t i0 = uq >> kFracBits;
        return Tap{static_cast<uint16_t>(i0), static_cast<uint8_t>(i0 + 1 < src_len_ ? 1 : 0),
                   static_cast<uint8_t>(uq & ((1u << kFracBits) - 1))};
    }

    // next() as the clamped position uq itself (i0 = uq >> 8, the weight
    // uq & 255; the step 0 exactly when i0 is src_len - 1), always inlined:
    // for the resampler's loops.
    __attribute__((always_inline)) uint32_t next_position() {
        constexpr uint32_t half = 1u << (kFracBits - 1);
        uint32_t uq = q_ < half ? 0u : q_ - half;
        if (uq > last_) uq = last_;
        q_ += dq_;
        r_ += dr_;
        if (r_ >= den_) {
            r_ -= den_;
            ++q_;
        }
        return uq;
    }

    // For an assembly loop that steps the walk itself, as next_position()
    // does: the object is the words q, r, dq, dr, den, last, src_len.
    static constexpr bool words_in_order() {
        return offsetof(AxisTaps, q_) == 0 && offsetof(AxisTaps, r_) == 4 &&
               offsetof(AxisTaps, dq_) == 8 && offsetof(AxisTaps, dr_) == 12 &&
               offsetof(AxisTaps, den_) == 16 && offsetof(AxisTaps, last_) == 20 &&
               offsetof(AxisTaps, src_len_) == 24 && sizeof(AxisTaps) == 28;
    }

private:
    uint32_t q_, r_, dq_, dr_;
    uint32_t den_, last_, src_len_;
};

// One destination pixel by the rule above, its taps given: the value
// resample() writes there (for a pixel sampled alone: a turned
// footprint's, a sparse grid's).
inline uint8_t bilinear_sample(const ImageView &src, Tap tx, Tap ty) {
    const uint8_t *r0 = src.row(ty.i0), *r1 = ty.step != 0 ? r0 + src.stride : r0;
    const uint32_t a = tx.i0, b = a + tx.step, wb = tx.frac, wa = 256u - wb;
    const uint32_t top = r0[a] * wa + r0[b] * wb, bottom = r1[a] * wa + r1[b] * wb;
    return static_cast<uint8_t>((top * (256u - ty.frac) + bottom * ty.frac + (1u << 15)) >> 16);
}

// Resample all of src into dst (dst_w x dst_h, rows dst_stride apart).
// Sizes are 1..EVOREG_MAX_DIMENSION; the caller has checked them.
void resample(const ImageView &src, uint8_t *dst, int32_t dst_w, int32_t dst_h,
              size_t dst_stride);

// The column taps of a resample from src_w to dst_w, made once and kept
// while those widths last: a streamed template's rows all share them.
class ColumnTaps {
public:
    // Room for taps of widths up to max_w (max_w * sizeof(Tap) bytes).
    void set_room(Tap *room) { taps_ = room; src_w_ = dst_w_ = 0; }
    const Tap *get(int32_t src_w, int32_t dst_w) {
        if (src_w != src_w_ || dst_w != dst_w_) {
            AxisTaps t(src_w, dst_w);
            for (int32_t i = 0; i < dst_w; ++i) taps_[i] = t.next();
            src_w_ = src_w, dst_w_ = dst_w;
        }
        return taps_;
    }

private:
    Tap *taps_ = nullptr;
    int32_t src_w_ = 0, dst_w_ = 0;
};

// n pixels of one destination row, their column taps given, from source
// rows r0 and r1 (r1 == r0 at the last) weighted by ty: the pixels
// resample() writes there.
void resample_taps(const uint8_t *r0, const uint8_t *r1, Tap ty, const Tap *taps, int32_t n,
                   uint8_t *out);

}  // namespace evoreg

#endif
