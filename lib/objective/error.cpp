#include "error.h"

namespace evoreg {

namespace {

// 128-bit products and differences in 64-bit halves, for footprints above
// 2^24 pixels (whose n sum a^2 can pass 64 bits): exact, the same on every
// build.
struct Wide {
    uint64_t hi, lo;
};

Wide times(uint64_t a, uint64_t b) {
    const uint64_t a0 = a & 0xFFFFFFFFu, a1 = a >> 32, b0 = b & 0xFFFFFFFFu, b1 = b >> 32;
    const uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    const uint64_t mid = (p00 >> 32) + (p01 & 0xFFFFFFFFu) + (p10 & 0xFFFFFFFFu);
    return Wide{p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32), (mid << 32) | (p00 & 0xFFFFFFFFu)};
}

bool below(Wide a, Wide b) { return a.hi < b.hi || (a.hi == b.hi && a.lo < b.lo); }

Wide minus(Wide a, Wide b) { return Wide{a.hi - b.hi - (a.lo < b.lo ? 1u : 0u), a.lo - b.lo}; }

int bit_length(Wide v) { return v.hi != 0 ? 64 + bit_length64(v.hi) : bit_length64(v.lo); }

uint64_t shifted(Wide v, int k) {
    if (k == 0) return v.lo;
    if (k >= 64) return v.hi >> (k - 64);
    return (v.lo >> k) | (v.hi << (64 - k));
}

}  // namespace

ZeroMeanError::Centred ZeroMeanError::centred(const FootprintSums &s) {
    const uint64_t n = s.n_in;
    if (n <= (uint64_t(1) << 24)) return centred_small(s);
    // Above: the products in 128 bits, the centred sums scaled down
    // together to below 2^62.
    const uint64_t sat = (s.saa + s.stt - s.ssd) / 2;  // exact: the sum of a t
    Centred c;
    const Wide aa = minus(times(n, s.saa), times(s.sa, s.sa));
    const Wide tt = minus(times(n, s.stt), times(s.st, s.st));
    const Wide p = times(n, sat), q = times(s.sa, s.st);
    const bool negative = below(p, q);
    const Wide at = negative ? minus(q, p) : minus(p, q);
    const int most = bit_length(aa) > bit_length(tt) ? bit_length(aa) : bit_length(tt);
    const int k = most > 62 ? most - 62 : 0;  // |at| <= max(aa, tt): it fits too
    c.aa = shifted(aa, k), c.tt = shifted(tt, k);
    const uint64_t m = shifted(at, k);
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
