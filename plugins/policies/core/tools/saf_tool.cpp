// gambench-saf: Schema-Affine Factorization of a trajectory CSV, and its inverse.
//   gambench-saf --in chunk.csv --out canonical.csv [--axes A] prints mu, U, sigma
//   gambench-saf --inverse --in canonical.csv --out chunk.csv
//   gambench-saf --chunk-length T --in chunks.csv --out canonical.csv
//       every T consecutive rows are one chunk, factorised on its own; the canonical
//       rows are written in the same order (no frame lines)
// Exit codes: 0 ok, 2 bad input.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "chunk_csv.hpp"
#include "policy_core/saf.hpp"

namespace {

using namespace gambench::policy_core;

torch::Tensor to_tensor(const std::vector<Waypoint>& waypoints) {
  auto chunk = torch::empty({1, static_cast<int64_t>(waypoints.size()), 7}, torch::kFloat64);
  auto a = chunk.accessor<double, 3>();
  for (std::size_t t = 0; t < waypoints.size(); ++t) {
    for (int i = 0; i < 7; ++i) a[0][static_cast<int64_t>(t)][i] = waypoints[t][static_cast<std::size_t>(i)];
  }
  return chunk;
}

// Every chunk of a (B, T, 7) batch, in order.
std::vector<Waypoint> to_waypoints(const torch::Tensor& chunks) {
  const auto c = chunks.contiguous();
  auto a = c.accessor<double, 3>();
  std::vector<Waypoint> waypoints;
  waypoints.reserve(static_cast<std::size_t>(c.size(0) * c.size(1)));
  for (int64_t b = 0; b < c.size(0); ++b) {
    for (int64_t t = 0; t < c.size(1); ++t) {
      Waypoint& w = waypoints.emplace_back();
      for (int i = 0; i < 7; ++i) w[static_cast<std::size_t>(i)] = a[b][t][i];
    }
  }
  return waypoints;
}

CsvFrame to_csv_frame(const SafFrame& frame) {
  CsvFrame out;
  for (int i = 0; i < 3; ++i) out.mu[static_cast<std::size_t>(i)] = frame.mu[0][i].item<double>();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.basis[static_cast<std::size_t>(3 * i + j)] = frame.basis[0][i][j].item<double>();
  }
  out.sigma = frame.sigma[0].item<double>();
  return out;
}

SafFrame from_csv_frame(const CsvFrame& frame) {
  return {torch::tensor(std::vector<double>(frame.mu.begin(), frame.mu.end()), torch::kFloat64).view({1, 3}),
          torch::tensor(std::vector<double>(frame.basis.begin(), frame.basis.end()), torch::kFloat64).view({1, 3, 3}),
          torch::tensor(std::vector<double>{frame.sigma}, torch::kFloat64)};
}

void print_frame(const CsvFrame& frame, std::size_t waypoints) {
  std::printf("waypoints: %zu\nmu:    [% .6f, % .6f, % .6f]\n", waypoints, frame.mu[0], frame.mu[1], frame.mu[2]);
  for (int i = 0; i < 3; ++i) {
    std::printf("%s [% .6f, % .6f, % .6f]\n", i == 0 ? "U:    " : "      ", frame.basis[3 * i], frame.basis[3 * i + 1],
                frame.basis[3 * i + 2]);
  }
  std::printf("sigma: %.6f\n", frame.sigma);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Schema-Affine Factorization of a trajectory CSV (x,y,z,rx,ry,rz,gripper per row)"};
  std::string in_path, out_path;
  bool inverse = false;
  std::string axes = "principal";
  app.add_option("--in", in_path, "input CSV")->required();
  // saf_axes_named refuses an unknown name, listing the known ones.
  app.add_option("--axes", axes, "basis U: principal (the paper's), motion, upright or heading");
  app.add_option("--out", out_path, "output CSV")->required();
  app.add_flag("--inverse", inverse, "invert: read a canonical CSV (with its '# saf' frame lines) back to the world");
  int64_t chunk_length = 0;
  app.add_option("--chunk-length", chunk_length, "many chunks: every T consecutive rows are one chunk")
      ->check(CLI::Range(int64_t{2}, int64_t{100000}))
      ->excludes("--inverse");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    ChunkFile input = read_chunk_csv(in_path);
    ChunkFile output;
    if (chunk_length > 0) {
      const auto rows = static_cast<int64_t>(input.waypoints.size());
      if (rows == 0 || rows % chunk_length != 0) {
        throw std::runtime_error(in_path + ": " + std::to_string(rows) + " rows are not a whole number of chunks of " +
                                 std::to_string(chunk_length));
      }
      SafOptions options;
      options.axes = saf_axes_named(axes);
      const auto chunks = to_tensor(input.waypoints).view({rows / chunk_length, chunk_length, 7});
      output.waypoints = to_waypoints(saf(chunks, options).canonical);
      std::cout << "chunks: " << rows / chunk_length << "\n";
    } else if (inverse) {
      if (!input.frame) throw std::runtime_error(in_path + ": no '# saf' frame lines; was it written by gambench saf?");
      output.waypoints = to_waypoints(decanonicalize(to_tensor(input.waypoints), from_csv_frame(*input.frame)));
    } else {
      // A frame needs a centroid, a spread and axes: one waypoint has none of them.
      if (input.waypoints.size() < 2) {
        throw std::runtime_error(in_path + ": a chunk needs at least 2 waypoints to define its frame, got " +
                                 std::to_string(input.waypoints.size()));
      }
      SafOptions options;
      options.axes = saf_axes_named(axes);
      const SafResult result = saf(to_tensor(input.waypoints), options);
      output.frame = to_csv_frame(result.frame);
      output.waypoints = to_waypoints(result.canonical);
      print_frame(*output.frame, output.waypoints.size());
    }
    write_chunk_csv(out_path, output);
    std::cout << "wrote " << out_path << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "gambench saf: " << e.what() << "\n";
    return 2;
  }
}
