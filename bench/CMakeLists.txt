# Google Benchmark programs; each reports ratios within one run.
