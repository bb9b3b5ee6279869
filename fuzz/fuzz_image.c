/* libFuzzer target for the tool's image loader: any bytes through
 * gray_image_load_memory(), the checks and then stb_image's decoder, which
 * fuzz/stb_image_impl.c compiles in with the sanitizers. An input must be
 * refused with a message or load with the size its header declares; the
 * decode limit (TOOL_MAX_DECODE_BYTES) keeps every input under the
 * fuzzer's -rss_limit_mb=2048. Seeds: fuzz/corpus/image/ (one small file of
 * each accepted format and variant, and the reviewer's reproducers). */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../tools/image_io.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    gray_image image;
    char err[512];
    if (gray_image_load_memory(data, size, "input", &image, err, sizeof err) == 0) {
        /* Every pixel was written: touch them all (MSan and valgrind see it). */
        static volatile unsigned sink;
        unsigned sum = 0;
        for (size_t k = 0; k < (size_t)image.width * (size_t)image.height; ++k)
            sum += image.pixels[k];
        sink = sum;
        if (image.width < 1 || image.height < 1) abort();
        gray_image_free(&image);
    } else if (err[0] == '\0' || strchr(err, '\n') != NULL) {
        abort(); /* a refusal is one line */
    }
    return 0;
}
