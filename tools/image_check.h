/* The gate in front of stb_image: an image file is read by the tool only
 * if it is one of the accepted formats (by its first bytes), its header is
 * sound, the data its header declares is all there and well formed, and
 * its decode fits the memory limit. Every check runs before stb_image sees
 * a byte, because stb_image 2.27 trusts its input: it hangs on a truncated
 * Radiance file, writes out of bounds on a JPEG whose Huffman counts pass
 * 256, reads past a 16-bit PPM, decodes phantom zeros past the end of any
 * truncated file and grows a zlib buffer without bound. */
#ifndef EVOREG_TOOL_IMAGE_CHECK_H
#define EVOREG_TOOL_IMAGE_CHECK_H

#include <stddef.h>
#include <stdint.h>

typedef enum image_format { IMAGE_PNG, IMAGE_JPEG, IMAGE_BMP, IMAGE_PNM } image_format;

typedef enum image_verdict {
    IMAGE_OK = 0,
    IMAGE_FOREIGN,         /* not PNG, JPEG, BMP or binary PGM/PPM; why names it if known */
    IMAGE_UNSUPPORTED,     /* an accepted format, in a variant stb_image 2.27 refuses or misreads */
    IMAGE_CORRUPT,         /* malformed, or shorter than its header declares */
    IMAGE_EMPTY,           /* zero width or height */
    IMAGE_TOO_LARGE,       /* more pixels than the limits allow */
    IMAGE_TOO_MUCH_MEMORY, /* the decode would need more than the limit */
} image_verdict;

/* The caller's limits, checked in this order: a side, the pixel count
 * (from the header alone), then the memory (once the file's structure is
 * known, before any data is inflated or decoded). */
typedef struct image_limits {
    int64_t max_side, max_pixels;
    uint64_t max_bytes; /* the file's bytes plus every buffer the check and stb_image allocate */
    int alpha;          /* nonzero: an image with alpha (facts->alpha) is decoded with it */
} image_limits;

/* What the checks found; filled as far as they got. */
typedef struct image_facts {
    image_format format;
    int64_t width, height;
    char kind[48]; /* "16-bit RGBA PNG", "progressive JPEG", ... for messages */
    int alpha;     /* a PNG with an alpha channel or transparency (tRNS): its pixels have alpha */
    uint64_t
        decode_bytes; /* upper bound of the heap a check or decode holds at once, file excluded */
} image_facts;

/* Check the size bytes at data. IMAGE_OK means stb_image's
 * stbi_load_from_memory(data, size, ..., n) may decode it, n 2 (gray and
 * alpha) if limits->alpha and facts->alpha, else 1, within
 * limits->max_bytes counting the size bytes themselves and, with alpha,
 * the caller's split of the two channels into planes (3 bytes a pixel). Otherwise why holds
 * the reason (for IMAGE_FOREIGN the format's name when the signature is
 * known, else an empty string). */
image_verdict image_check(const uint8_t *data, size_t size, const image_limits *limits,
                          image_facts *facts, char *why, size_t why_size);

#endif
