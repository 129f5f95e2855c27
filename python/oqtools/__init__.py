"""oqtools: the analysis and workflow tools of oqbench, one console entry (`oqtools COMMAND`).

Modules in layers; each imports only from the layers below it:

    cli                                   the console entry: dispatches to one command module
    summarize, sweep, thesis, tradeoff,   the commands (perf: a group of gate, timing, history,
    plot, images, embree_overhead, perf   check); thesis runs sweeps through the console entry
    slurm                                 the sweep's Slurm backend: a job array of points
    points, images                        one oqbench run of a sweep point; FLIP of a run's images
    runs                                  run folders: frames.csv, run.json, their figures
    common                                the checkout, oqbench, errors, formatting, optional packages

Python 3.11's standard library is enough for everything but plot, tradeoff, thesis, images and
`perf html`, which need the packages of python/requirements.txt (imported when they run).
"""
