# Start-up of the `texgrid` front (--help, --version, info on a small file): wall, CPU, peak RSS,
# shared objects loaded (build-*/bench/startup_bench [TEXGRID [OLD_TEXGRID]] [--runs N]).
texgrid_bench(startup_bench startup_bench.cpp LIBS fmt::fmt)
target_compile_definitions(startup_bench PRIVATE TEXGRID_BINARY="$<TARGET_FILE:texgrid>")
