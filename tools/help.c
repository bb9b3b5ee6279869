#include "help.h"

#include <string.h>

const char help_overview[] =
    "evoreg register SCENE TEMPLATE [--method NAME] [--preset NAME] [--budget N]\n"
    "                [--seed N] [--scale-min S] [--scale-max S] [--bounds X0,Y0,X1,Y1]\n"
    "                [--penalty C] [method options] [--max-error E] [--json]\n"
    "                [--overlay OUT.png]\n"
    "evoreg synth SCENE --crop X,Y,W,H --upscale F [--blur SIGMA] [--noise SIGMA]\n"
    "             [--vortex ANGLE[,RADIUS]] [--smudge LENGTH] [--stretch SX,SY]\n"
    "             [--seed N] -o TEMPLATE.png [--json]\n"
    "evoreg bench SCENE TEMPLATE --truth X,Y,S [bench options]\n"
    "evoreg bench --paper-case SCENE [distortions] [--seed N] [bench options]\n"
    "evoreg demo [SCENE]\n"
    "evoreg --help | evoreg COMMAND --help | evoreg --version\n"
    "\n"
    "Images: any format stb_image reads (PNG, JPEG, BMP, PGM/PPM, TGA, GIF first\n"
    "frame, PSD, HDR, PIC), converted to gray as (77 R + 150 G + 29 B) >> 8, alpha\n"
    "ignored; at most 32767 pixels a side and 67108864 (8192 x 8192) in all.\n"
    "Output files are written whole or not at all.\n"
    "Exit status: 0 ok, 1 registration failed or no match, 2 bad usage or input.\n"
    "'evoreg COMMAND --help' lists a command's options; the manual is\n"
    "tools/evoreg.1.md.\n";

static const char help_register[] =
    "usage: evoreg register SCENE TEMPLATE [options]\n"
    "Find the pose (x, y, s) at which TEMPLATE best matches SCENE and print it:\n"
    "x, y the footprint's top-left corner in SCENE, s the scale.\n"
    "  --method NAME          simplex (default), annealing, genetic, swarm,\n"
    "                         exhaustive\n"
    "  --preset NAME          annealing: fresh (default), keep-best, t0;\n"
    "                         swarm: paper (default), constriction\n"
    "  --budget N             most evaluations, 1..4294967295 (default 1000;\n"
    "                         exhaustive: its whole grid)\n"
    "  --seed N               seed of the run, 0..2^64-1 (default 1)\n"
    "  --scale-min S          smallest scale (default: footprint's short side 8 px)\n"
    "  --scale-max S          largest scale (default: the footprint fits SCENE)\n"
    "  --bounds X0,Y0,X1,Y1   range of the footprint's top-left corner (default:\n"
    "                         where the smallest footprint lies inside SCENE)\n"
    "  --penalty C            error per footprint pixel outside SCENE (default 1000)\n"
    "  --scale-step S         exhaustive: step between grid scales (default 0.01)\n"
    "  --grid-stride N        exhaustive: step between grid positions (default 1)\n"
    "  --starts N             simplex: coarse-grid minima refined, 1..8 (default 4)\n"
    "  --t-start T            annealing: start temperature, in units of twice the\n"
    "                         template's variance\n"
    "  --population N         genetic: population (default budget/10 in [10, 80])\n"
    "  --swarm-size N         swarm: particles (default 20)\n"
    "  --max-error E          exit 1, no match, if the best error is above E\n"
    "  --json                 print one JSON object instead of text\n"
    "  --overlay OUT.png      write SCENE with the found footprint drawn in red\n";

static const char help_synth[] =
    "usage: evoreg synth SCENE --crop X,Y,W,H --upscale F [distortions] -o OUT.png\n"
    "Cut the W x H region at (X, Y) out of SCENE, upscale it by F with the\n"
    "objective's bilinear pixel-centre rule, distort it, write it as a gray PNG\n"
    "and print the pose at which it truly sits, (X, Y, 1/F), and its footprint.\n"
    "  --crop X,Y,W,H           the region, inside SCENE\n"
    "  --upscale F              template size round(W*F) x round(H*F)\n"
    "  --blur SIGMA             Gaussian blur, SIGMA in [0.01, 100] px\n"
    "  --noise SIGMA            additive Gaussian noise, SIGMA in [0, 255] gray\n"
    "                           levels, clamped to 0..255\n"
    "  --vortex ANGLE[,RADIUS]  swirl about the centre: ANGLE degrees there,\n"
    "                           fading as (1 - r/RADIUS)^2 to none at RADIUS px\n"
    "                           (default half the short side)\n"
    "  --smudge LENGTH          smear along a random direction: each pixel the\n"
    "                           mean of the LENGTH px of that line centred on it,\n"
    "                           weights falling linearly, LENGTH in [0, 1000]\n"
    "  --stretch SX,SY          resize by SX and SY, each in [0.05, 20]; the truth\n"
    "                           becomes the mean scale sqrt(sx*sy) of the two\n"
    "                           axes, its footprint centred on the region\n"
    "  --seed N                 seed of the noise and smudge directions (default 1)\n"
    "  -o, --output OUT.png     the template\n"
    "  --json                   print one JSON object instead of text\n"
    "Distortions apply in the order given; each may be given more than once.\n";

static const char help_bench[] =
    "usage: evoreg bench SCENE TEMPLATE --truth X,Y,S [options]\n"
    "       evoreg bench --paper-case SCENE [distortions] [--seed N] [options]\n"
    "Run each method with seeds 1..N on one case; print per method the success\n"
    "rate (distance < 1), the 10-bin distance histogram as a bar chart, median\n"
    "and worst distance, median evaluations, pixel comparisons and time.\n"
    "  --truth X,Y,S       the pose at which TEMPLATE truly sits (see synth)\n"
    "  --paper-case SCENE  the paper's case: SCENE's 85x69 region at (109, 117)\n"
    "                      upscaled by 2, truth (109, 117, 0.5); synth's\n"
    "                      distortions and --seed apply to it\n"
    "  --runs N            runs per method, 1..100000 (default 50)\n"
    "  --methods LIST      all (default: every method but exhaustive) or a\n"
    "                      comma-separated list of simplex, annealing,\n"
    "                      annealing/keep-best, annealing/t0, genetic, swarm,\n"
    "                      swarm/paper, swarm/constriction, exhaustive\n"
    "  --budget N          evaluations per run (default 1000)\n"
    "  --scale-min S, --scale-max S, --bounds X0,Y0,X1,Y1, --penalty C and the\n"
    "                      method options of register; default bounds x, y in\n"
    "                      [0, W-1] x [0, H-1], s in [0.2, 1.5]\n"
    "  --csv OUT.csv       every run, one line each\n"
    "  --svg OUT.svg       the histograms side by side (the paper's Figure 5)\n"
    "  --png OUT.png       the same as a PNG, 300x290 px a panel, 4 to a row\n"
    "A progress bar is drawn on stderr when stderr is a terminal.\n";

static const char help_demo[] =
    "usage: evoreg demo [SCENE]\n"
    "Register the paper case of SCENE (default tests/data/astronaut.png) once\n"
    "with each method, seed 1, and print a line each.\n";

const char *help_command(const char *command) {
    if (strcmp(command, "register") == 0) return help_register;
    if (strcmp(command, "synth") == 0) return help_synth;
    if (strcmp(command, "bench") == 0) return help_bench;
    if (strcmp(command, "demo") == 0) return help_demo;
    return NULL;
}
