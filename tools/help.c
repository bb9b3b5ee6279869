#include "help.h"

#include <string.h>

const char help_overview[] =
    "evoreg register SCENE TEMPLATE [--method NAME] [--preset NAME]\n"
    "                [--preprocess NAME] [--budget N] [--pixel-budget N] [--seed N]\n"
    "                [--scale-min S] [--scale-max S] [--bounds X0,Y0,X1,Y1]\n"
    "                [--angles MIN,MAX] [--penalty C] [--objective NAME]\n"
    "                [method options] [--max-error E] [--accept-unreliable]\n"
    "                [--json] [--timing] [--timeout SECONDS]\n"
    "                [--workspace-limit BYTES] [--certify] [--overlay OUT.png]\n"
    "                [--matches K [--min-score S]] [--mask FILE | --no-mask]\n"
    "                [--score-map OUT.png]\n"
    "evoreg batch SCENE TEMPLATE... [-j N] [register options]\n"
    "evoreg batch --pairs FILE [-j N] [register options]\n"
    "evoreg synth SCENE --crop X,Y,W,H --upscale F [--angle DEG] [--blur SIGMA]\n"
    "             [--noise SIGMA] [--vortex ANGLE[,RADIUS]] [--smudge LENGTH]\n"
    "             [--stretch SX,SY] [--seed N] -o TEMPLATE.png [--json]\n"
    "evoreg bench SCENE TEMPLATE --truth X,Y,S [bench options]\n"
    "evoreg bench --paper-case SCENE [distortions] [--seed N] [bench options]\n"
    "evoreg demo [SCENE]\n"
    "evoreg --help | evoreg COMMAND --help | evoreg [COMMAND] --version\n"
    "\n"
    "Images: PNG, JPEG (baseline, progressive), BMP (uncompressed, 1 to 32 bits\n"
    "a pixel) and binary 8-bit PGM/PPM, checked whole before decoding (truncated or\n"
    "malformed files and other formats are refused), converted to gray as\n"
    "(77 R + 150 G + 29 B) >> 8; a PNG template's alpha is its mask (register,\n"
    "batch: nonzero counts) unless --mask FILE or --no-mask; at most 32767 pixels\n"
    "a side, 67108864 (8192 x 8192) in all, and 768 MiB of memory to decode.\n"
    "Output files are written whole or not at all. An option given twice is\n"
    "refused (but synth's and bench's distortions, which apply in turn).\n"
    "Exit status: 0 ok; 1 registration failed or no match (register: the verdict\n"
    "is not reliable, the error is above --max-error, or --timeout stopped it;\n"
    "batch: so for a pair); 2 bad usage or input (batch: a pair's too).\n"
    "'evoreg COMMAND --help' lists a command's options; the manual: man evoreg.\n";

static const char help_register[] =
    "usage: evoreg register SCENE TEMPLATE [options]\n"
    "Find the pose (x, y, s) at which TEMPLATE best matches SCENE and print it,\n"
    "x, y the footprint's top-left corner in SCENE and s the scale (with\n"
    "--angles, and its angle); then the verdict (is the match reliable?) and the\n"
    "work done.\n"
    "  --method NAME          auto (default), simplex, annealing, genetic, swarm,\n"
    "                         exhaustive\n"
    "  --preset NAME          with --method annealing: fresh (default), keep-best,\n"
    "                         t0; with --method swarm: paper (default),\n"
    "                         constriction\n"
    "  --preprocess NAME      where simplex, annealing, genetic and swarm start:\n"
    "                         pyramid (default: the coarse-to-fine search), grid\n"
    "                         (simplex only: the paper's coarse grid, coarser\n"
    "                         where the budgets need it) or none; auto always\n"
    "                         runs the pyramid, exhaustive none\n"
    "  --budget N             most evaluations at full resolution, 1..4294967295\n"
    "                         (default 1000, 4000 with --angles: the library's;\n"
    "                         exhaustive: its whole grid); with a\n"
    "                         pixel budget it bounds the coarse work too, to\n"
    "                         2^24 + 2 x N x (SCENE's pixels) comparisons\n"
    "  --pixel-budget N       most pixel comparisons, coarse ones included,\n"
    "                         0..2^64-1, 0 no limit (default 4096 per SCENE\n"
    "                         pixel; exhaustive: no limit)\n"
    "  --workspace-limit BYTES\n"
    "                         most bytes of workspace the run may take,\n"
    "                         0..2^64-1, 0 no limit (default); a smaller one\n"
    "                         gives the same result, more slowly\n"
    "  --seed N               annealing, genetic, swarm: seed of the run,\n"
    "                         0..2^64-1 (default 1); the other methods draw no\n"
    "                         random numbers\n"
    "  --scale-min S          smallest scale (default: footprint's short side 8 px)\n"
    "  --scale-max S          largest scale (default: the footprint fits SCENE)\n"
    "  --bounds X0,Y0,X1,Y1   range of the footprint's top-left corner (default:\n"
    "                         where the smallest footprint lies inside SCENE)\n"
    "  --angles MIN,MAX       range of the footprint's turn about its centre, in\n"
    "                         degrees clockwise on screen, -180 <= MIN <= MAX <=\n"
    "                         180 (default 0,0: no turn; -180,180: any); x, y\n"
    "                         stay the unturned footprint's corner; not with\n"
    "                         --preprocess grid (exhaustive, --certify: proved\n"
    "                         over an angle grid); its default --budget is 4000\n"
    "                         (README, Turned templates)\n"
    "  --penalty C            error per footprint pixel outside SCENE, 0..30000\n"
    "                         (default 1000)\n"
    "  --objective NAME       what the run minimises: zncc (default), the mean\n"
    "                         squared difference normalised to zero mean, blind\n"
    "                         to brightness and contrast (a template from another\n"
    "                         picture), or ssd, the paper's (bench's protocol)\n"
    "  --mask FILE            count only the template pixels where FILE, a gray\n"
    "                         image of TEMPLATE's size (colour converted as\n"
    "                         TEMPLATE), is nonzero; default: a PNG TEMPLATE's\n"
    "                         alpha, if it has one (nonzero alpha counts)\n"
    "  --no-mask              count every template pixel, its alpha ignored\n"
    "  --min-side N           pyramid: shortest footprint side searched at a\n"
    "                         coarse level, 4..64 (default 6)\n"
    "  --candidates N         pyramid: poses carried from level to level, 1..16\n"
    "                         (default 4)\n"
    "  --scale-step S         exhaustive: step between grid scales (default 0.01)\n"
    "  --grid-stride N        exhaustive: step between grid positions (default 1)\n"
    "  --starts N             simplex: coarse minima refined, 1..8 (default 4)\n"
    "  --t-start T            annealing: start temperature, 0..30000, in units of\n"
    "                         twice the template's variance\n"
    "  --population N         genetic: population, 2..65535 (default budget/10\n"
    "                         in [10, 80])\n"
    "  --swarm-size N         swarm: particles, 1..65536 (default 20)\n"
    "  --max-error E          no match if the best error is above E\n"
    "  --accept-unreliable    exit 0 even if the verdict is not reliable\n"
    "  --certify              finish with a proof, within the budget, that the pose\n"
    "                         is the objective's exact minimum (not exhaustive,\n"
    "                         whose complete walk is one)\n"
    "  --timeout SECONDS      stop the run after SECONDS (a positive number) and\n"
    "                         print its best result so far; exit status 1\n"
    "  --json                 print one JSON object instead of text\n"
    "  --timing               print the run's time too (without it equal inputs\n"
    "                         print equal bytes)\n"
    "  --overlay OUT.png      write SCENE with the found footprint drawn (turned by\n"
    "                         its angle), solid red if reliable, else dashed\n"
    "                         yellow, the rival dashed magenta (the best ZNCC at\n"
    "                         the match's size well separated from it; with\n"
    "                         --score-map the map's), and a legend; where it\n"
    "                         went is one line on stderr\n"
    "  --score-map OUT.png    write the score map: at each footprint centre the\n"
    "                         best ZNCC of every footprint size between the scale\n"
    "                         limits wholly inside SCENE (a coarser level if that\n"
    "                         is too much work, as its legend says), coloured, a\n"
    "                         scale bar below; the match white, the rival dashed\n"
    "                         magenta; one line on stderr; not with --angles or a\n"
    "                         mask\n"
    "  --matches K            every instance: up to K matches, 1..16, best error\n"
    "                         first, none the same match as another (the first is\n"
    "                         the match above; the others from a search for every\n"
    "                         instance, the pyramid's with each band's candidates\n"
    "                         carried to full resolution, and the registration's\n"
    "                         candidates; --candidates raised to K unless given),\n"
    "                         listed after the work; --json's \"matches\", and\n"
    "                         --overlay draws each; the exit status is the first's\n"
    "                         (with --angles the first alone)\n"
    "  --min-score S          with --matches: no match scoring below S, -1..1\n"
    "                         (default 0); none: exit status 1\n"    "A method option applies to its method only (--min-side and --candidates to\n"
    "the pyramid search, --seed to the methods that draw random numbers): one\n"
    "that would change nothing is refused, and so is an option given twice.\n"
    "Reliable: score (the normalised cross-correlation at the match) >= 0.8, the\n"
    "rival's mismatch (1 - its score; the best candidate elsewhere) at least 2\n"
    "times the match's, and settled (no better pose a step or two away, and no pose\n"
    "2 px off nearly as good).\n"
    "Exit status: 0 a reliable match; 1 not reliable (unless --accept-unreliable),\n"
    "the error above --max-error, stopped by --timeout or registration failed,\n"
    "with one line on stderr, the result still printed; 2 bad usage or input.\n"
    "A template larger than SCENE both ways, or flat, is noted on stderr.\n"
    "The line of what ran names a mask, if the run had one: mask alpha or mask\n"
    "file (--json's \"mask\": alpha, file or none), and the angles, if given.\n"
    "With --angles the pose line gives angle=A after s; --json's \"pose\" always\n"
    "has \"angle\" (0 unturned), \"centre\" [x, y] (what it turns about) and\n"
    "\"size\" [width, height], and \"angles\" is the range searched.\n"
    "A progress line is drawn on stderr when stderr is a terminal and the run\n"
    "takes more than a quarter of a second: the share of --budget used so far\n"
    "(exhaustive without --budget: evaluations, fraction done unknown).\n";

static const char help_batch[] =
    "usage: evoreg batch SCENE TEMPLATE... [-j N] [register options]\n"
    "       evoreg batch --pairs FILE [-j N] [register options]\n"
    "Register each TEMPLATE into SCENE, or each pair FILE lists, each as register\n"
    "does, N at a time on threads of their own; print a line per pair, in order,\n"
    "then a summary line (with --timing the time, the pairs a second and the\n"
    "threads): the same bytes for any N but the times. A thread reads a scene\n"
    "once for a run of pairs that share it.\n"
    "  -j N                   threads, 1..256, a workspace each (default: the\n"
    "                         cores online, at most one a pair)\n"
    "  --pairs FILE           one pair a line (paths relative to the working\n"
    "                         directory; blank lines and lines starting with #\n"
    "                         skipped; - reads standard input), as FILE's name\n"
    "                         says or else its first pair: SCENE TEMPLATE\n"
    "                         separated by blanks (.txt; paths without blanks),\n"
    "                         CSV scene,template[,option=value...] (.csv, or a\n"
    "                         comma), or JSON lines {\"scene\": SCENE, \"template\":\n"
    "                         TEMPLATE, \"option\": value...} (.jsonl, .ndjson,\n"
    "                         .json, or '{'); a pair's options are register's\n"
    "                         (budget=500, \"angles\": [-5, 5], true a flag),\n"
    "                         over the command line's\n"
    "  --json                 one JSON object a line: register's fields, with\n"
    "                         \"status\" and \"message\" after \"template\"; then the\n"
    "                         summary as an object\n"
    "  and every register option but --overlay, --score-map, --matches and\n"
    "  --min-score, for each pair (--timeout: each pair's own; --mask FILE: the\n"
    "  one mask of every template, each of FILE's size; by default each\n"
    "  template's own alpha)\n"
    "A pair's line: SCENE TEMPLATE, then the pose, footprint and error (with\n"
    "--angles the angle and centre too), the verdict and the work, and why it is\n"
    "no match if it is not a match. A pair whose file cannot be read or whose\n"
    "config is refused has \"bad input: REASON\" instead, and the batch goes on.\n"
    "On a terminal a bar on stderr counts the pairs done.\n"
    "Exit status: 2 bad usage (before any pair runs) or a pair's bad input; else\n"
    "1 if a pair is no match (as register exits 1); else 0.\n";

static const char help_synth[] =
    "usage: evoreg synth SCENE --crop X,Y,W,H --upscale F [distortions] -o OUT.png\n"
    "Cut the W x H region at (X, Y) out of SCENE, upscale it by F with the\n"
    "objective's bilinear pixel-centre rule, distort it, write it as a gray PNG\n"
    "and print the pose at which it truly sits, (X, Y, 1/F), and its footprint.\n"
    "  --crop X,Y,W,H           the region, inside SCENE\n"
    "  --upscale F              template size round(W*F) x round(H*F)\n"
    "  --angle DEG              turn the region about its centre by DEG degrees,\n"
    "                           -180..180, clockwise on screen (the turned region\n"
    "                           inside SCENE too): the truth's angle, for\n"
    "                           register --angles (bench takes no turned case)\n"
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
    "Distortions apply in the order given; each may be given more than once\n"
    "(any other option once only).\n";

static const char help_bench[] =
    "usage: evoreg bench SCENE TEMPLATE --truth X,Y,S [options]\n"
    "       evoreg bench --paper-case SCENE [distortions] [--seed N] [options]\n"
    "Run each method with seeds 1..N on one case as the paper did (its bounds,\n"
    "1000 evaluations, no pixel budget, the simplex on its coarse grid and the\n"
    "others without pre-processing); print per method the success rate\n"
    "(distance < 1), the 10-bin distance histogram as a bar chart, median and\n"
    "worst distance, median evaluations, pixel comparisons and time.\n"
    "  --truth X,Y,S       the pose at which TEMPLATE truly sits (see synth)\n"
    "  --paper-case SCENE  the paper's case: SCENE's 85x69 region at (109, 117)\n"
    "                      upscaled by 2, truth (109, 117, 0.5); synth's\n"
    "                      distortions and --seed apply to it\n"
    "  --runs N            runs per method, 1..100000 (default 50)\n"
    "  --methods LIST      all (default: every method but exhaustive, each\n"
    "                      once) or a comma-separated list of auto, simplex,\n"
    "                      annealing, annealing/keep-best, annealing/t0,\n"
    "                      genetic, swarm, swarm/constriction, exhaustive\n"
    "                      (and annealing/fresh, swarm/paper: the defaults)\n"
    "  --preprocess LIST   run each method with each of none, grid, pyramid\n"
    "                      that it takes (grid: simplex only); a row not the\n"
    "                      paper's is labelled METHOD/PREPROCESS\n"
    "  --budget N          evaluations per run (default 1000)\n"
    "  --pixel-budget N    pixel comparisons per run (default 0, no limit)\n"
    "  --workspace-limit BYTES\n"
    "                      most bytes of workspace per run (default 0, no\n"
    "                      limit): the same results, more slowly\n"
    "  --timeout SECONDS   stop each run after SECONDS; a run stopped counts\n"
    "                      with its best pose so far\n"
    "  --scale-min S, --scale-max S, --bounds X0,Y0,X1,Y1, --penalty C,\n"
    "                      --objective NAME and the method options of\n"
    "                      register; default bounds x, y in [0, W-1] x\n"
    "                      [0, H-1], s in [0.2, 1.5]\n"
    "  --csv OUT.csv       every run, one line each\n"
    "  --svg OUT.svg       the histograms side by side (the paper's Figure 5)\n"
    "  --png OUT.png       the same as a PNG, 300x290 px a panel, 4 to a row\n"
    "A progress bar is drawn on stderr when stderr is a terminal.\n";

static const char help_demo[] =
    "usage: evoreg demo [SCENE]\n"
    "Register the paper case of SCENE once with auto and each of the paper's\n"
    "methods as the paper ran them, seed 1, and print a line each. SCENE\n"
    "defaults to astronaut.png in the tool's data folder: PREFIX/share/evoreg\n"
    "once installed, tests/data (from the working directory) for a build in the\n"
    "source tree.\n";

/* Which commands take each option, so that one given to another command is
 * named as such rather than unknown. */
static const struct {
    const char *option, *commands;
} option_commands[] = {
    {"--method", "register and batch"},
    {"--preset", "register and batch"},
    {"--max-error", "register and batch"},
    {"--accept-unreliable", "register and batch"},
    {"--certify", "register and batch"},
    {"--timing", "register and batch"},
    {"--mask", "register and batch"},
    {"--no-mask", "register and batch"},
    {"--overlay", "register"},
    {"--score-map", "register"},
    {"--matches", "register"},
    {"--min-score", "register"},
    {"--pairs", "batch"},
    {"-j", "batch"},
    {"--json", "register, batch and synth"},
    {"--seed", "register, batch, synth and bench"},
    {"--timeout", "register, batch and bench"},
    {"--preprocess", "register, batch and bench"},
    {"--budget", "register, batch and bench"},
    {"--pixel-budget", "register, batch and bench"},
    {"--workspace-limit", "register, batch and bench"},
    {"--scale-min", "register, batch and bench"},
    {"--scale-max", "register, batch and bench"},
    {"--bounds", "register, batch and bench"},
    {"--angles", "register and batch"},
    {"--angle", "synth"},
    {"--penalty", "register, batch and bench"},
    {"--objective", "register, batch and bench"},
    {"--min-side", "register, batch and bench"},
    {"--candidates", "register, batch and bench"},
    {"--scale-step", "register, batch and bench"},
    {"--grid-stride", "register, batch and bench"},
    {"--starts", "register, batch and bench"},
    {"--t-start", "register, batch and bench"},
    {"--population", "register, batch and bench"},
    {"--swarm-size", "register, batch and bench"},
    {"--crop", "synth"},
    {"--upscale", "synth"},
    {"-o", "synth"},
    {"--output", "synth"},
    {"--blur", "synth and bench"},
    {"--noise", "synth and bench"},
    {"--vortex", "synth and bench"},
    {"--smudge", "synth and bench"},
    {"--stretch", "synth and bench"},
    {"--truth", "bench"},
    {"--paper-case", "bench"},
    {"--runs", "bench"},
    {"--methods", "bench"},
    {"--csv", "bench"},
    {"--svg", "bench"},
    {"--png", "bench"},
};

const char *help_option_commands(const char *option) {
    for (size_t k = 0; k < sizeof option_commands / sizeof option_commands[0]; ++k)
        if (strcmp(option, option_commands[k].option) == 0) return option_commands[k].commands;
    return NULL;
}

const char *help_command(const char *command) {
    if (strcmp(command, "register") == 0) return help_register;
    if (strcmp(command, "batch") == 0) return help_batch;
    if (strcmp(command, "synth") == 0) return help_synth;
    if (strcmp(command, "bench") == 0) return help_bench;
    if (strcmp(command, "demo") == 0) return help_demo;
    return NULL;
}
