/* Built against an installed evoreg with pkg-config (make check-install), as
 * a user's program would be: registers a template cut from a synthetic
 * scene and checks the pose. Exit 0 if found. Linked with the shared
 * library it uses the stable API only, a workspace of the size
 * evoreg_workspace_size() gives; linked statically, make check-install
 * defines EVOREG_STATIC_LINKING_ONLY and the workspace is a static buffer
 * sized by the header's macros. */
#include <stdio.h>
#include <stdlib.h>

#include <evoreg.h>

int main(void) {
    enum { W = 96, H = 80, TW = 24, TH = 20, X = 37, Y = 29 };
    static uint8_t scene[W * H], tmpl[TW * TH];
    uint32_t state = 12345;
    for (int i = 0; i < W * H; ++i) {
        state = state * 1103515245u + 12345u;
        scene[i] = (uint8_t)(state >> 24);
    }
    for (int y = 0; y < TH; ++y)
        for (int x = 0; x < TW; ++x) tmpl[y * TW + x] = scene[(y + Y) * W + x + X];
    const evoreg_image s = {scene, W, H, W}, t = {tmpl, TW, TH, TW};
    evoreg_config cfg;
    size_t need = 0;
    evoreg_status st = evoreg_config_init(&cfg, W, H, TW, TH);
    if (st == EVOREG_OK) st = evoreg_workspace_size(&cfg, W, H, TW, TH, &need);
    evoreg_result r;
#ifdef EVOREG_STATIC_LINKING_ONLY
    /* The default, auto with ZNCC: the pyramid and its rows. */
    static uint8_t ws[EVOREG_WORKSPACE_SIZE(EVOREG_CACHE_BYTES(W, H, 4),
                                            EVOREG_PYRAMID_BYTES(W, H, TW, TH, W, H, 4) +
                                                EVOREG_ZNCC_BYTES(W))];
    int32_t fw = 0, fh = 0;
    if (st == EVOREG_OK) st = evoreg_footprint(TW, TH, cfg.s_max, &fw, &fh);
    if (st == EVOREG_OK && (fw != W || fh != H || need > sizeof ws)) st = EVOREG_ERR_WORKSPACE;
    if (st == EVOREG_OK) st = evoreg_register(&s, &t, &cfg, ws, sizeof ws, &r);
#else
    void *ws = st == EVOREG_OK ? malloc(need) : NULL;
    if (ws != NULL) st = evoreg_register(&s, &t, &cfg, ws, need, &r);
    free(ws);
#endif
    if (st != EVOREG_OK) {
        fprintf(stderr, "install_check: %s\n", evoreg_status_string(st));
        return 1;
    }
    printf("install_check: version %d, pose (%d, %d) footprint %dx%d\n", evoreg_version(), r.pose.x,
           r.pose.y, r.fw, r.fh);
    return r.pose.x == X && r.pose.y == Y && r.fw == TW && r.fh == TH ? 0 : 1;
}
