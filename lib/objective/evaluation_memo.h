// Errors of full-resolution poses already evaluated, by pose and footprint.
//
// The objective is a pure function of (x, y, fw, fh), and the searches ask
// for the same poses again: each step of the descent (descent.h) re-reads
// most of the last step's neighbours, the verdict's descent from the result
// re-reads the polish's last step, and the methods that follow the pyramid
// return to poses they have tried (the paper case with auto: 184 of 447
// full-resolution evaluations, 379 budgeted and 68 the verdict's). The memo
// answers those without comparing a pixel.
//
// It sits below the run's accounting: a remembered pose is still a budgeted
// evaluation, charged its fw * fh, so a result never depends on what the
// memo holds (nor on the workspace that holds it).
//
// An open-addressed table (linear probing) over a region of the workspace,
// a power of two of entries up to kMaxEntries; it starts afresh once three
// quarters are taken. Deterministic, and no entry is ever lost but by that.
#ifndef EVOREG_EVALUATION_MEMO_H
#define EVOREG_EVALUATION_MEMO_H

#include <stddef.h>
#include <stdint.h>

#include "../common/numeric.h"

namespace evoreg {

struct MemoEntry {
    int32_t x, y, fw, fh;  // fw == 0: empty
    value error;
};

class EvaluationMemo {
public:
    // A table larger than this buys nothing on the cases measured (the
    // paper case asks for 263 poses in all).
    static constexpr uint32_t kMaxEntries = 1024;
    // A descent step asks for up to 68 poses, the next step again for most
    // of them: a smaller table, started afresh at three quarters, forgets
    // them first (the paper case in 16 KB: 64 entries saved nothing).
    static constexpr uint32_t kMinEntries = 128;

    // Takes the largest table that fits `bytes` at `region` (aligned to
    // 16), empty; none (every find() misses) if fewer than kMinEntries fit.
    void attach(void *region, size_t bytes);
    // Forgets everything (new images).
    void clear();

    bool find(int32_t x, int32_t y, int32_t fw, int32_t fh, value *error) const;
    void insert(int32_t x, int32_t y, int32_t fw, int32_t fh, value error);

    uint32_t capacity() const { return mask_ == 0 ? 0 : mask_ + 1; }

private:
    uint32_t home(int32_t x, int32_t y, int32_t fw, int32_t fh) const;
    // The entry holding the pose, or the empty one where its probe ends.
    uint32_t slot(int32_t x, int32_t y, int32_t fw, int32_t fh) const;

    MemoEntry *entries_ = nullptr;
    uint32_t mask_ = 0;  // capacity - 1, or 0 with no table
    uint32_t count_ = 0;
};

}  // namespace evoreg

#endif
