/* Linked on purpose against the other mode's archive by `make test`
 * (check-mode-mismatch), which passes only if the link fails. */
#include "../include/evoreg.h"

int main(void) {
    evoreg_config cfg;
    return evoreg_config_init(&cfg, 64, 64, 8, 8) == EVOREG_OK ? 0 : 1;
}
