#pragma once
// `graspsim bench` on the command line (cli_bench.cpp). The program links the allocation
// counter of tests/support/alloc_counter.hpp (its global operator new counts every call), which
// the command reads around each tick.
namespace CLI {
class App;
}

namespace graspsim::cli {

void add_bench_commands(CLI::App& app);  // cli_bench.cpp: bench

}  // namespace graspsim::cli
