/* The JPEG check: every segment, and every scan's entropy-coded data
 * decoded as stb_image will read it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image_formats.h"

/* More scans than any encoder writes: each one is a pass over the image,
 * so this bounds the time a small progressive file can take. */
#define JPEG_MAX_SCANS 128

/* A Huffman table as JPEG defines it: codes of each length 1..16 assigned
 * in order; the codes of length L are first[L] .. end[L]-1. */
typedef struct huff {
    int defined;
    uint8_t symbol[256];
    int32_t first[17], end[17], index[17];
    uint16_t fast[1 << 9]; /* by the next 9 bits: length << 8 | symbol, 0 for a longer code */
} huff;

typedef struct jpeg_comp {
    int id, h, v, tq, td, ta;
    int64_t bw, bh; /* blocks stb_image allocates (whole MCUs) */
    int64_t cw, ch; /* blocks with pixels: a one-component scan's extent */
    int scanned, dc_done;
    uint64_t *nonzero; /* progressive: the coefficients (bits 1..63) set so far, per block */
} jpeg_comp;

typedef struct bits {
    const uint8_t *d;
    size_t n, pos;
    uint64_t acc;    /* next bits from the top */
    int count, stop; /* bits in acc; stop: pos is at a marker or the end */
} bits;

typedef enum jpeg_pass { JPEG_HEADER, JPEG_WALK, JPEG_DECODE } jpeg_pass;

typedef struct jpeg {
    const uint8_t *d;
    size_t n, pos;
    const report *r;
    jpeg_pass pass;
    int frame, progressive, nc, hmax, vmax, scans;
    int64_t w, h, mcux, mcuy;
    uint32_t restart;
    int dqt[4];
    huff dc[4], ac[4];
    jpeg_comp comp[4];
    /* the scan being decoded */
    int ns, order[4], ss, se, ah, al;
    int32_t pred[4];
    uint32_t eob_run;
    bits b;
    int failed; /* a scan's data went wrong; why says how */
} jpeg;

static void bits_fill(bits *b) {
    while (b->count <= 56 && !b->stop) {
        if (b->pos >= b->n) {
            b->stop = 1;
            break;
        }
        const uint8_t byte = b->d[b->pos];
        if (byte == 0xFF) {
            /* As stb_image reads: fill bytes, then 0 for a data byte 0xFF or a marker. */
            size_t q = b->pos + 1;
            while (q < b->n && b->d[q] == 0xFF) ++q;
            if (q >= b->n || b->d[q] != 0) {
                b->stop = 1;
                break;
            }
            b->pos = q + 1;
        } else {
            b->pos++;
        }
        b->acc |= (uint64_t)byte << (56 - b->count);
        b->count += 8;
    }
}

/* n bits (1..16) as an unsigned number, or -1 past the scan's data. */
static int32_t get_bits(jpeg *j, int n) {
    bits *b = &j->b;
    if (b->count < n) bits_fill(b);
    if (b->count < n) {
        if (!j->failed)
            say(j->r, IMAGE_CORRUPT, "the JPEG's image data ends early (scan %d)", j->scans);
        j->failed = 1;
        return -1;
    }
    const int32_t v = (int32_t)(b->acc >> (64 - n));
    b->acc <<= n;
    b->count -= n;
    return v;
}

static int32_t extend(int32_t v, int s) {
    return v < (1 << (s - 1)) ? v - (1 << s) + 1 : v;
}

static int decode_symbol(jpeg *j, const huff *t) {
    bits *b = &j->b;
    if (b->count < 16) bits_fill(b);
    const uint32_t peek = (uint32_t)(b->acc >> 48);
    const uint16_t hit = t->fast[peek >> 7];
    if (hit != 0 && hit >> 8 <= b->count) {
        b->acc <<= hit >> 8;
        b->count -= hit >> 8;
        return hit & 0xFF;
    }
    for (int len = 1; len <= 16; ++len) {
        const int32_t code = (int32_t)(peek >> (16 - len));
        if (code < t->end[len]) {
            if (len > b->count) break;
            b->acc <<= len;
            b->count -= len;
            return t->symbol[t->index[len] + code - t->first[len]];
        }
    }
    if (!j->failed)
        say(j->r, IMAGE_CORRUPT, "%s in the JPEG's image data (scan %d)",
            b->count < 16 && b->stop ? "the data ends early" : "a bad Huffman code", j->scans);
    j->failed = 1;
    return -1;
}

static int bad_data(jpeg *j, const char *what) {
    if (!j->failed)
        say(j->r, IMAGE_CORRUPT, "%s in the JPEG's image data (scan %d)", what, j->scans);
    j->failed = 1;
    return -1;
}

/* A DC difference; the running value stays within 16 bits, so that stb_image's
 * products with it stay within int. */
static int dc_step(jpeg *j, int c, const huff *t) {
    const int s = decode_symbol(j, t);
    if (s < 0) return -1;
    if (s > 11) return bad_data(j, "a DC difference of more than 11 bits");
    int32_t diff = 0;
    if (s > 0) {
        const int32_t v = get_bits(j, s);
        if (v < 0) return -1;
        diff = extend(v, s);
    }
    j->pred[c] += diff;
    if (j->pred[c] > 32767 || j->pred[c] < -32767) return bad_data(j, "a DC value out of range");
    return 0;
}

/* The block decoders consume the bits exactly as stb_image 2.27's do, and
 * refuse (where stb_image would run on, read past the data or overflow)
 * runs past the block's end, codes past the scan's data, and coefficients
 * that would not survive its 16-bit store. */
static int baseline_block(jpeg *j, int c) {
    const jpeg_comp *k = &j->comp[c];
    if (dc_step(j, c, &j->dc[k->td]) < 0) return -1;
    for (int i = 1; i < 64;) {
        const int rs = decode_symbol(j, &j->ac[k->ta]);
        if (rs < 0) return -1;
        const int run = rs >> 4, size = rs & 15;
        if (size == 0) {
            if (run == 0) break;
            if (run != 15) return bad_data(j, "a bad AC code");
            i += 16;
            if (i > 64) return bad_data(j, "a zero run past the block's end");
            continue;
        }
        i += run;
        if (i > 63) return bad_data(j, "a coefficient past the block's end");
        if (get_bits(j, size) < 0) return -1;
        ++i;
    }
    return 0;
}

static int dc_block(jpeg *j, int c) {
    if (j->ah == 0) return dc_step(j, c, &j->dc[j->comp[c].td]);
    return get_bits(j, 1) < 0 ? -1 : 0;
}

static int eob_run(jpeg *j, int run) {
    j->eob_run = (1u << run) - 1;
    if (run > 0) {
        const int32_t extra = get_bits(j, run);
        if (extra < 0) return -1;
        j->eob_run += (uint32_t)extra;
    }
    return 0;
}

static int ac_first_block(jpeg *j, int c, uint64_t *nz) {
    if (j->eob_run > 0) {
        --j->eob_run;
        return 0;
    }
    for (int i = j->ss; i <= j->se;) {
        const int rs = decode_symbol(j, &j->ac[j->comp[c].ta]);
        if (rs < 0) return -1;
        const int run = rs >> 4, size = rs & 15;
        if (size == 0) {
            if (run < 15) return eob_run(j, run);
            i += 16;
            if (i > j->se + 1) return bad_data(j, "a zero run past the band's end");
            continue;
        }
        i += run;
        if (i > j->se) return bad_data(j, "a coefficient past the band's end");
        const int32_t v = get_bits(j, size);
        if (v < 0) return -1;
        const int32_t value = extend(v, size);
        if ((value < 0 ? -value : value) > (32767 >> j->al))
            return bad_data(j, "a coefficient out of range");
        *nz |= (uint64_t)1 << i;
        ++i;
    }
    return 0;
}

static int ac_refine_block(jpeg *j, int c, uint64_t *nz) {
    if (j->eob_run > 0) {
        --j->eob_run;
        for (int i = j->ss; i <= j->se; ++i)
            if ((*nz >> i & 1) && get_bits(j, 1) < 0) return -1;
        return 0;
    }
    int i = j->ss;
    do {
        const int rs = decode_symbol(j, &j->ac[j->comp[c].ta]);
        if (rs < 0) return -1;
        int run = rs >> 4;
        const int size = rs & 15;
        int place = 0;
        if (size == 0) {
            if (run < 15) {
                if (eob_run(j, run) < 0) return -1;
                run = 64; /* corrections to the band's end */
            } else {
                place = 1; /* sixteen zeros, the last one "placed" */
            }
        } else {
            if (size != 1) return bad_data(j, "a refinement of more than one bit");
            if (get_bits(j, 1) < 0) return -1;
            place = 2;
        }
        int placed = 0;
        while (i <= j->se) {
            const int at = i++;
            if (*nz >> at & 1) {
                if (get_bits(j, 1) < 0) return -1;
            } else if (run == 0) {
                if (place == 2) *nz |= (uint64_t)1 << at;
                placed = 1;
                break;
            } else {
                --run;
            }
        }
        if (place && !placed) return bad_data(j, "a coefficient past the band's end");
    } while (i <= j->se);
    return 0;
}

static int decode_block(jpeg *j, int c, int64_t bx, int64_t by) {
    if (!j->progressive) return baseline_block(j, c);
    if (j->ss == 0) return dc_block(j, c);
    uint64_t *nz = &j->comp[c].nonzero[by * j->comp[c].bw + bx];
    return j->ah == 0 ? ac_first_block(j, c, nz) : ac_refine_block(j, c, nz);
}

/* Between restart intervals: nothing but the last byte's padding, then RSTn. */
static int restart_marker(jpeg *j) {
    bits *b = &j->b;
    bits_fill(b);
    if (!b->stop || b->count >= 8 || b->pos >= b->n) return bad_data(j, "a missing restart marker");
    size_t q = b->pos;
    while (q < b->n && b->d[q] == 0xFF) ++q;
    if (q >= b->n || b->d[q] < 0xD0 || b->d[q] > 0xD7)
        return bad_data(j, "a missing restart marker");
    b->pos = q + 1;
    b->acc = 0, b->count = 0, b->stop = 0;
    memset(j->pred, 0, sizeof j->pred);
    j->eob_run = 0;
    return 0;
}

/* One scan's data, every MCU of it, as stb_image walks them. */
static int decode_scan(jpeg *j) {
    memset(&j->b, 0, sizeof j->b);
    j->b.d = j->d, j->b.n = j->n, j->b.pos = j->pos;
    memset(j->pred, 0, sizeof j->pred);
    j->eob_run = 0;
    int64_t todo = j->restart ? (int64_t)j->restart : -1;
    if (j->ns == 1) {
        const int c = j->order[0];
        const jpeg_comp *k = &j->comp[c];
        for (int64_t y = 0; y < k->ch; ++y)
            for (int64_t x = 0; x < k->cw; ++x) {
                if (decode_block(j, c, x, y) < 0) return -1;
                if (--todo == 0 && !(y == k->ch - 1 && x == k->cw - 1)) {
                    if (restart_marker(j) < 0) return -1;
                    todo = j->restart;
                }
            }
    } else {
        for (int64_t my = 0; my < j->mcuy; ++my)
            for (int64_t mx = 0; mx < j->mcux; ++mx) {
                for (int s = 0; s < j->ns; ++s) {
                    const int c = j->order[s];
                    const jpeg_comp *k = &j->comp[c];
                    for (int y = 0; y < k->v; ++y)
                        for (int x = 0; x < k->h; ++x)
                            if (decode_block(j, c, mx * k->h + x, my * k->v + y) < 0) return -1;
                }
                if (--todo == 0 && !(my == j->mcuy - 1 && mx == j->mcux - 1)) {
                    if (restart_marker(j) < 0) return -1;
                    todo = j->restart;
                }
            }
    }
    j->pos = j->b.pos;
    return 0;
}

/* Past a scan's data: the next marker that is not a restart (nor a stuffed 0). */
static size_t next_marker(const uint8_t *d, size_t n, size_t pos) {
    while (pos + 1 < n) {
        const uint8_t *ff = memchr(d + pos, 0xFF, n - pos - 1);
        if (ff == NULL) break;
        pos = (size_t)(ff - d);
        const uint8_t m = d[pos + 1];
        if (m != 0 && m != 0xFF && (m < 0xD0 || m > 0xD7)) return pos;
        ++pos;
    }
    return n;
}

static image_verdict jpeg_sof(jpeg *j, image_facts *f, const uint8_t *s, uint32_t len, int m) {
    const report *r = j->r;
    if (j->frame) return say(r, IMAGE_CORRUPT, "a second JPEG frame header (SOF)");
    j->frame = 1;
    j->progressive = m == 0xC2;
    snprintf(f->kind, sizeof f->kind, "%s JPEG", j->progressive ? "progressive" : "baseline");
    if (len < 6) return say(r, IMAGE_CORRUPT, "a short JPEG frame header");
    j->h = be16(s + 1), j->w = be16(s + 3), j->nc = s[5];
    f->width = j->w, f->height = j->h;
    if (s[0] != 8)
        return say(r, IMAGE_UNSUPPORTED, "a JPEG of %d-bit samples (stb_image reads 8-bit)", s[0]);
    if (j->nc != 1 && j->nc != 3 && j->nc != 4)
        return say(r, IMAGE_UNSUPPORTED, "a JPEG of %d components (stb_image reads 1, 3 or 4)",
                   j->nc);
    if (len != 6 + 3 * (uint32_t)j->nc)
        return say(r, IMAGE_CORRUPT, "a bad JPEG frame header length");
    j->hmax = 1, j->vmax = 1;
    for (int c = 0; c < j->nc; ++c) {
        jpeg_comp *k = &j->comp[c];
        k->id = s[6 + 3 * c], k->h = s[7 + 3 * c] >> 4, k->v = s[7 + 3 * c] & 15,
        k->tq = s[8 + 3 * c];
        if (k->h < 1 || k->h > 4 || k->v < 1 || k->v > 4 || k->tq > 3)
            return say(r, IMAGE_CORRUPT, "a bad JPEG component (sampling or table)");
        for (int e = 0; e < c; ++e)
            if (j->comp[e].id == k->id)
                return say(r, IMAGE_CORRUPT, "two JPEG components with one id");
        if (k->h > j->hmax) j->hmax = k->h;
        if (k->v > j->vmax) j->vmax = k->v;
    }
    if (j->w == 0) return IMAGE_EMPTY;
    if (j->h == 0)
        return say(r, IMAGE_UNSUPPORTED,
                   "a JPEG whose height is set later (DNL), which stb_image "
                   "does not read");
    for (int c = 0; c < j->nc; ++c)
        if (j->hmax % j->comp[c].h != 0 || j->vmax % j->comp[c].v != 0)
            return say(r, IMAGE_UNSUPPORTED, "JPEG subsampling that is not a whole ratio");
    j->mcux = (j->w + 8 * j->hmax - 1) / (8 * j->hmax);
    j->mcuy = (j->h + 8 * j->vmax - 1) / (8 * j->vmax);
    for (int c = 0; c < j->nc; ++c) {
        jpeg_comp *k = &j->comp[c];
        k->bw = j->mcux * k->h, k->bh = j->mcuy * k->v;
        k->cw = ((j->w * k->h + j->hmax - 1) / j->hmax + 7) / 8;
        k->ch = ((j->h * k->v + j->vmax - 1) / j->vmax + 7) / 8;
    }
    return IMAGE_OK;
}

/* stb_image's own checks (stbi__process_marker), and the sum of counts that
 * it does not make: more than 256 codes overrun its tables. */
static image_verdict jpeg_dht(jpeg *j, const uint8_t *s, uint32_t len) {
    const report *r = j->r;
    while (len > 0) {
        if (len < 17) return say(r, IMAGE_CORRUPT, "a JPEG Huffman table (DHT) cut short");
        const int tc = s[0] >> 4, th = s[0] & 15;
        if (tc > 1 || th > 3)
            return say(r, IMAGE_CORRUPT, "a JPEG Huffman table of class %d, id %d", tc, th);
        huff *t = tc == 0 ? &j->dc[th] : &j->ac[th];
        uint32_t total = 0;
        for (int l = 1; l <= 16; ++l) total += s[l];
        if (total > 256)
            return say(r, IMAGE_CORRUPT,
                       "a JPEG Huffman table (DHT) whose counts sum to %u, more "
                       "than 256",
                       (unsigned)total);
        int32_t code = 0, index = 0;
        for (int l = 1; l <= 16; ++l) {
            t->first[l] = code, t->index[l] = index;
            code += s[l], index += s[l];
            t->end[l] = code;
            if (code > (1 << l))
                return say(r, IMAGE_CORRUPT, "a JPEG Huffman table with too many short codes");
            code <<= 1;
        }
        if (len - 17 < total) return say(r, IMAGE_CORRUPT, "a JPEG Huffman table (DHT) cut short");
        memset(t->symbol, 0, sizeof t->symbol);
        memcpy(t->symbol, s + 17, total);
        memset(t->fast, 0, sizeof t->fast);
        for (int l = 1; l <= 9; ++l)
            for (int32_t c = t->first[l]; c < t->end[l]; ++c)
                for (int32_t low = 0; low < 1 << (9 - l); ++low)
                    t->fast[c << (9 - l) | low] =
                        (uint16_t)(l << 8 | t->symbol[t->index[l] + c - t->first[l]]);
        t->defined = 1;
        s += 17 + total, len -= 17 + total;
    }
    return IMAGE_OK;
}

static image_verdict jpeg_dqt(jpeg *j, const uint8_t *s, uint32_t len) {
    while (len > 0) {
        const int p = s[0] >> 4, t = s[0] & 15;
        if (p > 1 || t > 3)
            return say(j->r, IMAGE_CORRUPT, "a JPEG quantisation table of precision %d, id %d", p,
                       t);
        const uint32_t size = 1 + 64 * (p + 1u);
        if (len < size)
            return say(j->r, IMAGE_CORRUPT, "a JPEG quantisation table (DQT) cut short");
        j->dqt[t] = 1;
        s += size, len -= size;
    }
    return IMAGE_OK;
}

static image_verdict jpeg_sos(jpeg *j, const uint8_t *s, uint32_t len) {
    const report *r = j->r;
    if (!j->frame) return say(r, IMAGE_CORRUPT, "JPEG image data (SOS) before the frame header");
    if (++j->scans > JPEG_MAX_SCANS)
        return say(r, IMAGE_UNSUPPORTED, "a JPEG of more than %d scans", JPEG_MAX_SCANS);
    j->ns = len > 0 ? s[0] : 0;
    if (j->ns < 1 || j->ns > j->nc || len != 4 + 2 * (uint32_t)j->ns)
        return say(r, IMAGE_CORRUPT, "a bad JPEG scan header");
    for (int i = 0; i < j->ns; ++i) {
        int c = 0;
        while (c < j->nc && j->comp[c].id != s[1 + 2 * i]) ++c;
        if (c == j->nc) return say(r, IMAGE_CORRUPT, "a JPEG scan of an unknown component");
        for (int e = 0; e < i; ++e)
            if (j->order[e] == c)
                return say(r, IMAGE_CORRUPT, "a JPEG scan names a component twice");
        j->order[i] = c;
        j->comp[c].td = s[2 + 2 * i] >> 4, j->comp[c].ta = s[2 + 2 * i] & 15;
        if (j->comp[c].td > 3 || j->comp[c].ta > 3)
            return say(r, IMAGE_CORRUPT, "a bad JPEG scan table");
    }
    const uint8_t *t = s + 1 + 2 * j->ns;
    j->ss = t[0], j->se = t[1], j->ah = t[2] >> 4, j->al = t[2] & 15;
    if (!j->progressive) {
        if (j->ss != 0 || j->ah != 0 || j->al != 0)
            return say(r, IMAGE_CORRUPT, "a bad baseline JPEG scan");
        j->se = 63;
    } else if (j->ss > j->se || j->se > 63 || j->ah > 13 || j->al > 13 ||
               (j->ss == 0 && j->se != 0) || (j->ss > 0 && j->ns != 1)) {
        return say(r, IMAGE_CORRUPT, "a bad progressive JPEG scan");
    }
    for (int i = 0; i < j->ns; ++i) {
        jpeg_comp *k = &j->comp[j->order[i]];
        if (!j->dqt[k->tq])
            return say(r, IMAGE_CORRUPT, "a JPEG scan before its quantisation table");
        const int dc = !j->progressive || (j->ss == 0 && j->ah == 0),
                  ac = !j->progressive || j->ss > 0;
        if ((dc && !j->dc[k->td].defined) || (ac && !j->ac[k->ta].defined))
            return say(r, IMAGE_CORRUPT, "a JPEG scan before its Huffman table");
        /* stb_image keeps coefficients in memory that only a first DC scan clears. */
        if (j->progressive && j->ss == 0 && j->ah == 0) {
            if (k->dc_done)
                return say(r, IMAGE_CORRUPT, "a second first DC scan of a JPEG component");
            k->dc_done = 1;
        } else if (j->progressive && !k->dc_done) {
            return say(r, IMAGE_CORRUPT, "a progressive JPEG scan before its component's DC scan");
        }
        k->scanned = 1;
    }
    return IMAGE_OK;
}

/* Blocks in the scan and the fewest bits they take: a baseline block at
 * least a DC and an end-of-block code, a DC block one bit; AC scans may
 * cover thousands of blocks with one end-of-band run. */
static uint64_t scan_min_bits(const jpeg *j) {
    if (j->progressive && j->ss > 0) return 0;
    uint64_t blocks = 0;
    if (j->ns == 1) {
        blocks = (uint64_t)(j->comp[j->order[0]].cw * j->comp[j->order[0]].ch);
    } else {
        for (int i = 0; i < j->ns; ++i)
            blocks += (uint64_t)(j->comp[j->order[i]].h * j->comp[j->order[i]].v);
        blocks *= (uint64_t)(j->mcux * j->mcuy);
    }
    return j->progressive ? blocks : 2 * blocks;
}

/* The marker segments from SOI to EOI. JPEG_HEADER stops after the frame
 * header; JPEG_WALK skips each scan's data by its markers; JPEG_DECODE
 * decodes it. */
static image_verdict jpeg_walk(jpeg *j, image_facts *f) {
    const report *r = j->r;
    const uint8_t *d = j->d;
    const size_t n = j->n;
    j->pos = 2;
    for (;;) {
        if (j->pos >= n || d[j->pos] != 0xFF)
            return say(r, IMAGE_CORRUPT,
                       j->pos >= n ? "the file ends before the JPEG's end (EOI)"
                                   : "no JPEG marker where one should be");
        while (j->pos < n && d[j->pos] == 0xFF) ++j->pos;
        if (j->pos >= n) return say(r, IMAGE_CORRUPT, "the file ends before the JPEG's end (EOI)");
        const int m = d[j->pos++];
        if (m == 0xD9) break;
        if (m == 0xD8 || m == 0x01 || (m >= 0xD0 && m <= 0xD7) || m == 0)
            return say(r, IMAGE_CORRUPT, "a JPEG marker 0x%02X out of place", m);
        if (n - j->pos < 2 || be16(d + j->pos) < 2 || be16(d + j->pos) > n - j->pos)
            return say(r, IMAGE_CORRUPT, "the file ends inside a JPEG segment (marker 0x%02X)", m);
        const uint32_t len = be16(d + j->pos) - 2;
        const uint8_t *s = d + j->pos + 2;
        j->pos += 2 + len;
        image_verdict v = IMAGE_OK;
        if (m == 0xC0 || m == 0xC1 || m == 0xC2) {
            v = jpeg_sof(j, f, s, len, m);
            if (v == IMAGE_OK && j->pass == JPEG_HEADER) return IMAGE_OK;
            if (v == IMAGE_OK && j->pass == JPEG_DECODE && j->progressive)
                for (int c = 0; c < j->nc; ++c) {
                    jpeg_comp *k = &j->comp[c];
                    k->nonzero = calloc((size_t)(k->bw * k->bh), sizeof *k->nonzero);
                    if (k->nonzero == NULL) return say(r, IMAGE_TOO_MUCH_MEMORY, "out of memory");
                }
        } else if (m >= 0xC3 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
            return say(r, IMAGE_UNSUPPORTED,
                       "a %s JPEG (stb_image reads baseline and progressive "
                       "Huffman-coded ones)",
                       m & 8       ? "arithmetic-coded"
                       : m == 0xC3 ? "lossless"
                                   : "hierarchical");
        } else if (m == 0xCC) {
            return say(r, IMAGE_UNSUPPORTED,
                       "an arithmetic-coded JPEG (stb_image reads Huffman-coded ones)");
        } else if (m == 0xC4) {
            v = jpeg_dht(j, s, len);
        } else if (m == 0xDB) {
            v = jpeg_dqt(j, s, len);
        } else if (m == 0xDD) {
            if (len != 2) return say(r, IMAGE_CORRUPT, "a bad JPEG restart interval (DRI)");
            j->restart = be16(s);
        } else if (m == 0xDA) {
            v = jpeg_sos(j, s, len);
            if (v != IMAGE_OK) return v;
            if (j->pass == JPEG_DECODE) {
                if (decode_scan(j) < 0) return IMAGE_CORRUPT;
            } else {
                const size_t end = next_marker(d, n, j->pos);
                if ((uint64_t)(end - j->pos) * 8 < scan_min_bits(j))
                    return say(r, IMAGE_CORRUPT,
                               end >= n
                                   ? "the file ends inside the JPEG's image data"
                                   : "the JPEG's scan %d is too short for its %lldx%lld pixels",
                               j->scans, (long long)j->w, (long long)j->h);
            }
            j->pos = next_marker(d, n, j->pos);
            if (j->pos >= n)
                return say(r, IMAGE_CORRUPT, "the file ends inside the JPEG's image data");
        } else if (m == 0xDC) {
            if (!j->frame || len != 2 || be16(s) != j->h)
                return say(r, IMAGE_CORRUPT, "a bad JPEG DNL marker");
        } else if (!((m >= 0xE0 && m <= 0xEF) || m == 0xFE)) {
            return say(r, IMAGE_UNSUPPORTED, "an unknown JPEG marker 0x%02X", m);
        }
        if (v != IMAGE_OK) return v;
    }
    if (!j->frame) return say(r, IMAGE_CORRUPT, "a JPEG without a frame header (SOF)");
    if (j->scans == 0) return say(r, IMAGE_CORRUPT, "a JPEG without image data (SOS)");
    for (int c = 0; c < j->nc; ++c)
        if (!j->comp[c].scanned || (j->progressive && !j->comp[c].dc_done))
            return say(r, IMAGE_CORRUPT, "a JPEG whose component %d has no image data", c + 1);
    return IMAGE_OK;
}

/* stb_image's buffers (stbi__process_frame_header, load_jpeg_image): each
 * component's samples in whole MCUs (and, progressive, its 16-bit
 * coefficients), a line buffer each and the one-channel output; the check
 * holds a 64-bit mask per block of a progressive image. */
static uint64_t jpeg_decode_bytes(const jpeg *j) {
    uint64_t stb = (uint64_t)(j->w * j->h) + 1, check = 0;
    for (int c = 0; c < j->nc; ++c) {
        const uint64_t samples = (uint64_t)(j->comp[c].bw * j->comp[c].bh) * 64;
        stb += samples + 15 + (uint64_t)j->w + 3;
        if (j->progressive) stb += 2 * samples + 15, check += samples / 8;
    }
    return max_u64(stb, check);
}

static void jpeg_free(jpeg *j) {
    for (int c = 0; c < 4; ++c) free(j->comp[c].nonzero);
}

image_verdict jpeg_check(const uint8_t *d, size_t n, const image_limits *lim, image_facts *f,
                                const report *r) {
    jpeg *j = calloc(1, sizeof *j);
    if (j == NULL) return say(r, IMAGE_TOO_MUCH_MEMORY, "out of memory");
    image_verdict v = IMAGE_OK;
    for (int pass = JPEG_HEADER; pass <= JPEG_DECODE && v == IMAGE_OK; ++pass) {
        jpeg_free(j);
        memset(j, 0, sizeof *j);
        j->d = d, j->n = n, j->r = r, j->pass = (jpeg_pass)pass;
        v = jpeg_walk(j, f);
        if (v == IMAGE_OK && pass == JPEG_HEADER) v = gate_size(f, lim);
        if (v == IMAGE_OK && pass == JPEG_WALK) v = gate_memory(f, n, lim, jpeg_decode_bytes(j));
    }
    jpeg_free(j);
    free(j);
    return v;
}

