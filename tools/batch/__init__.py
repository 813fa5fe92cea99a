"""Batch timing runs of rendertool and the comparison report built from their raw results.

    matrix.py        the run matrix (presets, TOML/JSON files, command-line lists) expanded into cells
    binary.py        what a rendertool binary is and knows: commit, options and their allowed values
    scenes.py        scene specifications: repository paths, shared scenes, scenes made by make_scene.py
    runner.py        one cell on a worker (warm-up + N repetitions); the raw store, resume, progress
    dask_backend.py  cells handed to Dask distributed: a local cluster or a scheduler with remote workers
    exr.py           a reader for the scanline EXRs rendertool writes, and a hash of their pixels
    compare.py       EXR comparison: rendertool-compare's errors plus SSIM on tone-mapped images
    report.py        raw results into a Markdown report with tables and PNG plots

The entry point is tools/comparison.py (run, report, compare, cells).
"""
