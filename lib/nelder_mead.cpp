#include "nelder_mead.h"

namespace evoreg {

void NelderMead::clamp_into_box(real *x) const {
    const Problem &p = run_.problem();
    for (int d = 0; d < n_; ++d) {
        if (!(x[d] >= p.lower[d])) x[d] = p.lower[d];
        if (x[d] > p.upper[d]) x[d] = p.upper[d];
    }
}

void NelderMead::update_psum() {
    for (int d = 0; d < n_; ++d) {
        real sum = real(0);
        for (int i = 0; i <= n_; ++i) sum += p_[i][d];
        psum_[d] = sum;
    }
}

value NelderMead::noise(value temperature) {
    if (!(temperature > value(0))) return value(0);
    return value_times(temperature, run_.rng().neg_log_unit());
}

bool NelderMead::start(const real *base, const real *step) {
    const Problem &p = run_.problem();
    for (int i = 0; i <= n_; ++i) {
        for (int d = 0; d < n_; ++d) p_[i][d] = base[d];
        clamp_into_box(p_[i]);
        if (i > 0) {
            const int d = i - 1;
            const real up = p_[i][d] + step[d];
            p_[i][d] = up <= p.upper[d] ? up : p_[i][d] - step[d];
            clamp_into_box(p_[i]);
        }
        if (!run_.evaluate(p_[i], &y_[i])) return false;
    }
    update_psum();
    unchanged_ = 0;
    return true;
}

bool NelderMead::try_move(int hi, real factor, value temperature, value *yhi, value *yflu) {
    const real f1 = (real(1) - factor) / real_from_int(n_);
    const real f2 = f1 - factor;
    real trial[kMaxDim];
    for (int d = 0; d < n_; ++d) trial[d] = psum_[d] * f1 - p_[hi][d] * f2;
    clamp_into_box(trial);
    value y;
    if (!run_.evaluate(trial, &y)) return false;
    // amebsa: the trial's value is fluctuated downwards, the stored ones up.
    *yflu = y - noise(temperature);
    if (*yflu < *yhi) {
        y_[hi] = y;
        *yhi = *yflu;
        for (int d = 0; d < n_; ++d) {
            psum_[d] += trial[d] - p_[hi][d];
            p_[hi][d] = trial[d];
        }
    }
    return true;
}

bool NelderMead::shrink_towards(int lo) {
    for (int i = 0; i <= n_; ++i) {
        if (i == lo) continue;
        for (int d = 0; d < n_; ++d) p_[i][d] = real(0.5) * (p_[i][d] + p_[lo][d]);
        if (!run_.evaluate(p_[i], &y_[i])) return false;
    }
    update_psum();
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
