"""What accuracy costs in time: ``whitted study SCENE [--size WxH] [--out DIR] [--repeat K]``.

Every accuracy knob of the renders is turned alone, from the scene's own settings, and each run is
timed and compared with a ground truth:

==============  =================================================================================
truth           n = 16 (16 x 16 rays per pixel at the sub-cell centres), max_depth 16, min_weight 0;
                first checked at a small size against the reference engine (printed)
``aa``          uniform n x n supersampling, n in 1, 2, 3, 4, 6, 8
``adaptive``    one ray per pixel, then 4 x 4 where a neighbour differs by more than T
                (`whitted.sampling.camera_rays`), T in 0.3, 0.1, 0.03, 0.01, 0.003
``recursive``   the same, recursing once more: 2 x 2 rays in sub-cells that differ from a
                neighbouring sub-cell by more than 10 T; T in 0.1, 0.03, 0.01, 0.003
``footprint``   the same two levels and the footprint rule (`whitted.plugin.footprint`): T in 0.3, 0.1,
                0.03
``corners``     Whitted's own scheme (`whitted.sampling.corners`), rays at shared pixel corners, cells split
                where their corners differ by more than T: 2 levels (4x4), 3 levels (8x8), and 3
                levels with the footprint rule; T in 0.3, 0.1, 0.03 (, 0.01)
``max_depth``   1 .. 10
``min_weight``  0, 1/1024, 1/256, 1/64, 1/16 (a branch lighter than this is not traced)
``size``        the image at 1/2, 1 and 2 times the study's size (cost only: no error)
==============  =================================================================================

Each run: ``time_s`` is the median wall time of K warm renders (the first render, which compiles
the kernels, is timed apart: its compile time is ``compile_s``, near 0 when Dr.Jit's kernel cache
on disk already holds them from an earlier study), ``rays`` the rays cast by kind,
and its error against the truth: FLIP mean, CIEDE2000 mean and 99th percentile, RMSE (the metrics
of `whitted.tools.compare`). All runs cast their camera rays through `whitted.sampling.camera_rays`, whatever
sampler the scene names, so that "n x n" means the same sub-cell centres everywhere; the study's
size may differ from the film's but must keep its aspect ratio.

It writes DIR/study.json (one row per run), DIR/study.csv, DIR/study.md (the table, and what
each adaptive knob buys against uniform 4 x 4, saying so plainly where it costs more) and
DIR/study.png (error against time, log-log, one series per knob, the Pareto front marked and
only its points labelled).

The study's rooms: `whitted.tools.study.sweep` (the whole study, `run_study`),
`whitted.tools.study.plan` (what is run: the knobs and their values),
`whitted.tools.study.runs` (rendering and timing one setting, its error against the truth),
`whitted.tools.study.report` (the four files). The command's options are in
`whitted.tools.cli.study`. Importing this package loads nothing more (the command's --help
reads the plan).
"""
