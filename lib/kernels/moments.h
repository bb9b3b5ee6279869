// The zero-mean objective's kernels: besides the SSD, the sums of each
// side and of its squares, from which the correlation follows
// (objective/error.h).
#ifndef EVOREG_MOMENTS_H
#define EVOREG_MOMENTS_H

#include <stddef.h>
#include <stdint.h>

namespace evoreg {

// Over a w x h rectangle of a (rows a_stride apart) against t (t_stride
// apart): sum a, sum a^2, sum t, sum t^2 and sum (a - t)^2, added to
// out[0..4]. Rows summed in 32 bits (a row of at most EVOREG_MAX_DIMENSION
// pixels keeps each below 2^31), rows in 64: exact on every build.
struct PatchMoments {
    uint64_t sa, saa, st, stt, ssd;
};
void add_moments(const uint8_t *a, size_t a_stride, const uint8_t *t, size_t t_stride, int32_t w,
                 int32_t h, PatchMoments *out);
// The same but the template's own sums (st, stt left as they are): for a
// footprint whose template sums are known already.
void add_scene_moments(const uint8_t *a, size_t a_stride, const uint8_t *t, size_t t_stride,
                       int32_t w, int32_t h, PatchMoments *out);

// The sum of a w x h rectangle's pixels and of their squares, added to
// *sum and *squares (rows in 32 bits, as add_moments()).
void add_box_sums(const uint8_t *a, size_t a_stride, int32_t w, int32_t h, uint64_t *sum,
                  uint64_t *squares);

// Windows' sums by columns: the sums of a and a^2 down each of `columns`
// columns over `rows` rows (set), moved down a row (the row leaving, the
// row entering), and the w-wide windows' sums over them at `count`
// positions (count + w - 1 <= columns). Each column's sums below 2^32 (rows
// * 255^2 < 2^32) keep them exact modulo 2^32.
void column_sums(const uint8_t *a, size_t a_stride, int32_t columns, int32_t rows, uint32_t *ca,
                 uint32_t *caa);
void move_columns(const uint8_t *leaving, const uint8_t *entering, int32_t columns, uint32_t *ca,
                  uint32_t *caa);
void column_windows(const uint32_t *ca, const uint32_t *caa, int32_t w, int32_t count,
                    uint32_t *sa, uint32_t *saa);

}  // namespace evoreg

#endif
