/* A complete firmware: find a part in a camera frame.
 *
 * The camera driver leaves a QQVGA (160x120) 8-bit gray frame in RAM; the
 * part to look for is a 40x30 template in flash; a static workspace, sized
 * at compile time by evoreg.h's macros, is all the memory the library gets.
 * The firmware registers the template with the default method (auto) and
 * prints the pose, the verdict and the instructions it took. The same file
 * builds for the host against the fixed library (board_host.c), where it
 * prints the same pose line bit for bit: `make port-test` compares them.
 * port/README.md walks through it. */
#define EVOREG_FIXED_POINT /* the library's Q16.16 build: no floating point */
/* A static workspace sized at compile time: the header's static-linking
 * section, true of the library this firmware links. */
#define EVOREG_STATIC_LINKING_ONLY
#include "../../include/evoreg.h"

#include "board.h"
#include "frame.h" /* the camera stand-in: frame_fill(); part.h: the template */

/* The scale range the part may take in the frame: 20x15 to 80x60 pixels. */
#define S_MIN EVOREG_REAL(0.5)
#define S_MAX EVOREG_REAL(2.0)
#define FW_MAX 80 /* the footprint at S_MAX: evoreg_footprint(40, 30, 2.0) */
#define FH_MAX 60
#define CACHE_SLOTS 2
#define CANDIDATES EVOREG_MAX_CANDIDATES /* 16: this part needs them (README) */

/* The camera's frame buffer (a DMA target on a real board). */
static uint8_t frame[FRAME_W * FRAME_H];

/* The workspace: the footprint cache and the pyramid search (auto's
 * pre-processing); evoreg_workspace_size() is checked against it below. */
static uint8_t workspace[EVOREG_WORKSPACE_SIZE(
    EVOREG_CACHE_BYTES(FW_MAX, FH_MAX, CACHE_SLOTS),
    EVOREG_PYRAMID_BYTES(FRAME_W, FRAME_H, PART_W, PART_H, FW_MAX, FH_MAX, CANDIDATES))];

static void print_int(int64_t v) {
    char text[24];
    int at = 23;
    uint64_t u = v < 0 ? 0 - (uint64_t)v : (uint64_t)v;
    text[at] = '\0';
    do {
        text[--at] = (char)('0' + (int)(u % 10u));
        u /= 10u;
    } while (u != 0);
    if (v < 0) text[--at] = '-';
    board_write(text + at);
}

/* A Q16.16 (or Q47.16) number as a decimal with 4 places, rounded; in
 * integers. */
static void print_q16(int64_t raw) {
    const uint64_t u = raw < 0 ? 0 - (uint64_t)raw : (uint64_t)raw;
    uint64_t whole = u >> 16, frac = ((u & 0xFFFFu) * 10000u + 32768u) >> 16;
    if (frac == 10000u) whole += 1, frac = 0;
    if (raw < 0) board_write("-");
    print_int((int64_t)whole);
    board_write(".");
    print_int((int64_t)(frac / 1000u));
    print_int((int64_t)(frac / 100u % 10u));
    print_int((int64_t)(frac / 10u % 10u));
    print_int((int64_t)(frac % 10u));
}

static int fail(const char *what, evoreg_status st) {
    board_write(what);
    board_write(": ");
    board_write(evoreg_status_string(st));
    board_write("\n");
    return 1;
}

int main(void) {
    const evoreg_image scene = {frame, FRAME_W, FRAME_H, FRAME_W};
    const evoreg_image part = {part_pixels, PART_W, PART_H, PART_W};
    evoreg_config cfg;
    evoreg_result res;
    evoreg_status st;
    size_t need = 0;
    int32_t fw = 0, fh = 0;
    uint64_t t0, t1;

    if (frame_fill(frame) != 0) return fail("camera", EVOREG_ERR_INTERNAL);

    st = evoreg_config_init(&cfg, FRAME_W, FRAME_H, PART_W, PART_H);
    if (st != EVOREG_OK) return fail("evoreg_config_init", st);
    cfg.s_min = S_MIN;
    cfg.s_max = S_MAX;
    cfg.cache_slots = CACHE_SLOTS;
    cfg.pyramid.candidates = CANDIDATES;
    /* The part's template was taken by this camera: the paper's objective
     * (SSD), about a third of the zero-mean one's cost on target. */
    cfg.objective = EVOREG_OBJECTIVE_SSD;

    /* The static buffer's macros and the library agree. */
    st = evoreg_footprint(PART_W, PART_H, S_MAX, &fw, &fh);
    if (st == EVOREG_OK && (fw != FW_MAX || fh != FH_MAX)) st = EVOREG_ERR_WORKSPACE;
    if (st == EVOREG_OK) st = evoreg_workspace_size(&cfg, FRAME_W, FRAME_H, PART_W, PART_H, &need);
    if (st == EVOREG_OK && need > sizeof workspace) st = EVOREG_ERR_WORKSPACE;
    if (st != EVOREG_OK) return fail("workspace", st);

    t0 = board_instructions();
    st = evoreg_register(&scene, &part, &cfg, workspace, sizeof workspace, &res);
    t1 = board_instructions();
    if (st != EVOREG_OK) return fail("evoreg_register", st);

    board_write("part at x=");
    print_int(res.pose.x);
    board_write(" y=");
    print_int(res.pose.y);
    board_write(" s=");
    print_q16(res.pose.s);
    board_write(" (");
    print_int(res.pose.s);
    board_write("/65536), footprint ");
    print_int(res.fw);
    board_write("x");
    print_int(res.fh);
    board_write(", error ");
    print_q16(res.error);
    board_write(" (");
    print_int(res.error);
    board_write("/65536), score ");
    print_q16(res.score);
    board_write(res.reliable ? ", reliable" : ", NOT reliable");
    board_write(res.saturated ? ", saturated\n" : "\n");

    board_write("evaluations ");
    print_int(res.evaluations);
    board_write(", pixel comparisons ");
    print_int((int64_t)res.pixel_comparisons);
    board_write(", workspace ");
    print_int((int64_t)sizeof workspace);
    board_write(" bytes\n");
    if (t1 > t0) {
        board_write("evoreg_register: ");
        print_int((int64_t)(t1 - t0));
        board_write(" instructions; stack high-water ");
        print_int(board_stack_used());
        board_write(" bytes\n");
    }
    return res.reliable && !res.saturated ? 0 : 2;
}
