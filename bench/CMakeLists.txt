# Google Benchmark targets are added by the modules they measure.
