#include "nelder_mead.h"

namespace evoreg {

value NelderMead::noise(value temperature) {
    if (!(temperature > value(0))) return value(0);
    return value_times(temperature, run_.rng().neg_log_unit());
}

bool NelderMead::start(const real *base, const real *step) {
    const Problem &p = run_.problem();
    for (int i = 0; i <= n_; ++i) {
        for (int d = 0; d < n_; ++d) p_[i][d] = base[d];
        run_.clamp(p_[i]);
        if (i > 0) {
            // A step that would leave the box, on either side, goes the other way.
            const int d = i - 1;
            const real there = p_[i][d] + step[d];
            p_[i][d] = there >= p.lower[d] && there <= p.upper[d] ? there : p_[i][d] - step[d];
            run_.clamp(p_[i]);
        }
        if (!run_.evaluate(p_[i], &y_[i])) return false;
    }
    unchanged_ = 0;
    return true;
}

// Numerical Recipes' amotsa, written around the centroid c of the other
// vertices: trial = c + factor * (p_hi - c). The fixed build's Q16.16 cannot
// hold a sum of coordinates near its range, but c and p_hi - c stay inside
// the box's span; a trial that saturates is outside the box and is clamped.
bool NelderMead::try_move(int hi, real factor, value temperature, value *yhi, value *yflu) {
    real trial[kMaxDim];
    for (int d = 0; d < n_; ++d) {
        real others[kMaxDim];
        int k = 0;
        for (int i = 0; i <= n_; ++i)
            if (i != hi) others[k++] = p_[i][d];
        const real c = real_mean(others, n_);
        trial[d] = c + factor * (p_[hi][d] - c);
    }
    run_.clamp(trial);
    value y;
    if (!run_.evaluate(trial, &y)) return false;
    // amebsa: the trial's value is fluctuated downwards, the stored ones up.
    *yflu = y - noise(temperature);
    if (*yflu < *yhi) {
        y_[hi] = y;
        *yhi = *yflu;
        for (int d = 0; d < n_; ++d) p_[hi][d] = trial[d];
    }
    return true;
}

bool NelderMead::shrink_towards(int lo) {
    for (int i = 0; i <= n_; ++i) {
        if (i == lo) continue;
        // Halfway towards the best vertex; the difference stays in range.
        for (int d = 0; d < n_; ++d) p_[i][d] = p_[lo][d] + real(0.5) * (p_[i][d] - p_[lo][d]);
        if (!run_.evaluate(p_[i], &y_[i])) return false;
    }
    return true;
}

bool NelderMead::iterate(value temperature) {
    if (run_.stopped()) return false;

    // Before the move: the rounded vertices and values, to detect a stall.
    real before[kMaxDim + 1][kMaxDim];
    value before_y[kMaxDim + 1];
    for (int i = 0; i <= n_; ++i) {
        run_.snap(p_[i], before[i]);
        before_y[i] = y_[i];
    }

    // The highest, next-highest and lowest vertex by fluctuated value.
    int lo = 0, hi = 1;
    value ylo = y_[0] + noise(temperature), ynhi = ylo;
    value yhi = y_[1] + noise(temperature);
    if (ylo > yhi) {
        hi = 0, lo = 1;
        ynhi = yhi, yhi = ylo, ylo = ynhi;
    }
    for (int i = 2; i <= n_; ++i) {
        const value yt = y_[i] + noise(temperature);
        if (yt <= ylo) lo = i, ylo = yt;
        if (yt > yhi) {
            ynhi = yhi, hi = i, yhi = yt;
        } else if (yt > ynhi) {
            ynhi = yt;
        }
    }

    value ytry;
    bool ok = try_move(hi, real(-1), temperature, &yhi, &ytry);  // reflect
    if (ok && ytry <= ylo) {
        ok = try_move(hi, real(2), temperature, &yhi, &ytry);  // expand
    } else if (ok && ytry >= ynhi) {
        const value ysave = yhi;
        ok = try_move(hi, real(0.5), temperature, &yhi, &ytry);  // contract
        if (ok && ytry >= ysave) ok = shrink_towards(lo);
    }

    bool same = true;
    for (int i = 0; i <= n_ && same; ++i) {
        real now[kMaxDim];
        run_.snap(p_[i], now);
        same = y_[i] == before_y[i];
        for (int d = 0; d < n_; ++d) same = same && now[d] == before[i][d];
    }
    unchanged_ = same ? unchanged_ + 1 : 0;
    return ok;
}

bool NelderMead::converged(const real *tolerance) const {
    value ylo = y_[0], yhi = y_[0];
    for (int i = 1; i <= n_; ++i) {
        if (y_[i] < ylo) ylo = y_[i];
        if (y_[i] > yhi) yhi = y_[i];
    }
    if (values_agree(yhi, ylo)) return true;
    for (int d = 0; d < n_; ++d) {
        real lo = p_[0][d], hi = p_[0][d];
        for (int i = 1; i <= n_; ++i) {
            if (p_[i][d] < lo) lo = p_[i][d];
            if (p_[i][d] > hi) hi = p_[i][d];
        }
        if (!(hi - lo < tolerance[d])) return false;
    }
    return true;
}

}  // namespace evoreg
