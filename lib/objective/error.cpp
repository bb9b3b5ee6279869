#include "error.h"

#include "../common/wide.h"

namespace evoreg {

ZeroMeanError::Centred ZeroMeanError::centred(const FootprintSums &s) {
    const uint64_t n = s.n_in;
    if (n <= (uint64_t(1) << 24)) return centred_small(s);
    // Above: the products in 128 bits, the centred sums scaled down
    // together to below 2^62.
    const uint64_t sat = (s.saa + s.stt - s.ssd) / 2;  // exact: the sum of a t
    Centred c;
    const Wide aa = wide_minus(wide_times(n, s.saa), wide_times(s.sa, s.sa));
    const Wide tt = wide_minus(wide_times(n, s.stt), wide_times(s.st, s.st));
    const Wide p = wide_times(n, sat), q = wide_times(s.sa, s.st);
    const bool negative = wide_below(p, q);
    const Wide at = negative ? wide_minus(q, p) : wide_minus(p, q);
    const int most = wide_bit_length(aa) > wide_bit_length(tt) ? wide_bit_length(aa) : wide_bit_length(tt);
    const int k = most > 62 ? most - 62 : 0;  // |at| <= max(aa, tt): it fits too
    c.aa = wide_shifted(aa, k), c.tt = wide_shifted(tt, k);
    const uint64_t m = wide_shifted(at, k);
    c.at = negative ? -static_cast<int64_t>(m) : static_cast<int64_t>(m);
    return c;
}

value ZeroMeanError::error(const FootprintSums &s, const ErrorTerms &terms) {
    if (s.n_in == 0 && s.n_out == 0) return value_unmatched();
    const value outside = value_penalty(terms.penalty, s.n_out);
    if (s.n_in == 0) return outside;
    const Centred c = centred(s);
    const value inside = value_mismatch(terms.scale, c.at, c.aa, c.tt);
    return s.n_out == 0 ? inside : inside + outside;
}

uint64_t ZeroMeanError::correlation_limit(value threshold, const ErrorTerms &terms) {
    // In units of 2^-16: the scale rounded down, the threshold up, so that
    // rho = num / s16 lies below 1 - (threshold + margin) / scale.
    const int64_t s16 = value_q16(terms.scale, false), t16 = value_q16(threshold, true);
    if (s16 <= 0) return 0;
    const int64_t margin = (s16 >> 18) + 5;
    const int64_t num = s16 - t16 - margin;
    if (num <= 0) return 0;
    // floor(rho^2 2^32) < 2^32 (num < s16 <= 2^31).
    const uint64_t n2 = uint64_t(num) * uint64_t(num), d2 = uint64_t(s16) * uint64_t(s16);
    return wide_divided(wide_times(n2, uint64_t(1) << 32), d2, false);
}

value template_scale(const ImageView &tmpl, const ImageView *mask) {
    const auto counts = [&](int32_t i, int32_t j) {
        return !kMaskBuilt || mask == nullptr || mask->row(j)[i] != 0;
    };
    uint64_t n = 0, sum = 0;
    for (int32_t j = 0; j < tmpl.height; ++j)
        for (int32_t i = 0; i < tmpl.width; ++i)
            if (counts(i, j)) sum += tmpl.row(j)[i], ++n;
    if (n == 0) return value(0);
    const int32_t mean = int32_t((sum + n / 2) / n);
    uint64_t squares = 0;
    for (int32_t j = 0; j < tmpl.height; ++j)
        for (int32_t i = 0; i < tmpl.width; ++i) {
            if (!counts(i, j)) continue;
            const int32_t d = int32_t(tmpl.row(j)[i]) - mean;
            squares += uint64_t(d * d);
        }
    return value_ratio(2 * squares, n);
}

}  // namespace evoreg
