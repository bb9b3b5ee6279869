/* Built against an installed evoreg with pkg-config (make check-install), as
 * a user's program would be: registers a template cut from a synthetic
 * scene and checks the pose. Exit 0 if found. */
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
    void *ws = st == EVOREG_OK ? malloc(need) : NULL;
    evoreg_result r;
    if (ws != NULL) st = evoreg_register(&s, &t, &cfg, ws, need, &r);
    free(ws);
    if (st != EVOREG_OK) {
        fprintf(stderr, "install_check: %s\n", evoreg_status_string(st));
        return 1;
    }
    printf("install_check: version %d, pose (%d, %d) footprint %dx%d\n", evoreg_version(), r.pose.x,
           r.pose.y, r.fw, r.fh);
    return r.pose.x == X && r.pose.y == Y && r.fw == TW && r.fh == TH ? 0 : 1;
}
