#include "policy_core/chunk_tokenizers.hpp"

#include <action_codecs/beast_codec.hpp>
#include <action_codecs/bins_codec.hpp>
#include <action_codecs/fast_codec.hpp>
#include <stdexcept>

#include "policy_core/saf.hpp"

namespace gambench::policy_core {

namespace {

using action_codecs::BeastCodec;
using action_codecs::BinsCodec;
using action_codecs::BytePairEncoding;
using action_codecs::FastCodec;
using action_codecs::UniformQuantizer;

torch::Tensor to_tensor(const std::vector<double>& values) {
  return torch::tensor(values, torch::TensorOptions().dtype(torch::kFloat64));
}

std::vector<double> to_vector(const torch::Tensor& tensor) {
  const auto contiguous = tensor.to(torch::kFloat64).contiguous();
  return {contiguous.data_ptr<double>(), contiguous.data_ptr<double>() + contiguous.numel()};
}

void write_bounds(torch::serialize::OutputArchive& archive, const std::vector<double>& low, const std::vector<double>& high) {
  archive.write("low", to_tensor(low));
  archive.write("high", to_tensor(high));
}

std::pair<std::vector<double>, std::vector<double>> read_bounds(torch::serialize::InputArchive& archive) {
  torch::Tensor low, high;
  archive.read("low", low);
  archive.read("high", high);
  return {to_vector(low), to_vector(high)};
}

// At most `limit` chunks, evenly spaced: byte-pair training recounts every pair per merge.
std::vector<Eigen::MatrixXd> evenly_spaced(const std::vector<Eigen::MatrixXd>& chunks, std::size_t limit) {
  if (chunks.size() <= limit) return chunks;
  std::vector<Eigen::MatrixXd> kept;
  for (std::size_t i = 0; i < limit; ++i) kept.push_back(chunks[i * chunks.size() / limit]);
  return kept;
}

class FastTokenizer final : public ChunkTokenizer {
 public:
  void fit(const std::vector<Eigen::MatrixXd>& chunks, const Config& config) override {
    const int alphabet = 2 * FastCodec::coefficient_bound_for(chunks.front().rows(), config.real("fast.scale")) + 1;
    if (config.integer("fast.vocabulary") < alphabet) {
      throw ConfigError("fast.vocabulary", "fast.vocabulary=" + std::to_string(config.integer("fast.vocabulary")) +
                                               " is smaller than the " + std::to_string(alphabet) +
                                               " coefficient symbols of this horizon and fast.scale");
    }
    codec_ = FastCodec::fit(evenly_spaced(chunks, static_cast<std::size_t>(config.integer("fast.bpe_chunks"))),
                            options(config));
    pad_invalid_ = config.string("fast.invalid") == "pad";
  }
  int64_t vocabulary() const override { return codec().bpe().vocabulary(); }
  bool variable_length() const override { return true; }
  std::vector<int> encode(const Eigen::MatrixXd& chunk) const override { return codec().encode(chunk); }
  std::optional<Eigen::MatrixXd> decode(const std::vector<int>& tokens) const override { return codec().decode(tokens); }
  std::optional<Eigen::MatrixXd> repaired(const std::vector<int>& tokens) const override {
    if (!pad_invalid_) return std::nullopt;
    return codec().decode_cut_or_padded(tokens);
  }

  void save(torch::serialize::OutputArchive& archive) const override {
    write_bounds(archive, codec().low(), codec().high());
    std::vector<int64_t> merges;
    for (const auto& [left, right] : codec().bpe().merges()) merges.insert(merges.end(), {left, right});
    archive.write("merges", torch::tensor(merges, torch::kLong));
    archive.write("alphabet", torch::tensor(static_cast<int64_t>(codec().bpe().alphabet())));
  }
  void load(torch::serialize::InputArchive& archive, const Config& config, Eigen::Index waypoints) override {
    auto [low, high] = read_bounds(archive);
    torch::Tensor merges_tensor, alphabet;
    archive.read("merges", merges_tensor);
    archive.read("alphabet", alphabet);
    const auto flat = merges_tensor.contiguous();
    std::vector<std::pair<int, int>> merges;
    for (int64_t i = 0; i + 1 < flat.numel(); i += 2) {
      merges.emplace_back(static_cast<int>(flat[i].item<int64_t>()), static_cast<int>(flat[i + 1].item<int64_t>()));
    }
    codec_.emplace(waypoints, std::move(low), std::move(high), config.real("fast.scale"),
                   BytePairEncoding(static_cast<int>(alphabet.item<int64_t>()), std::move(merges)));
    pad_invalid_ = config.string("fast.invalid") == "pad";
  }

 private:
  static action_codecs::FastOptions options(const Config& config) {
    return {.scale = config.real("fast.scale"), .vocabulary = static_cast<int>(config.integer("fast.vocabulary"))};
  }
  const FastCodec& codec() const {
    if (!codec_) throw std::logic_error("fast: the tokenizer is used before fit() or load()");
    return *codec_;
  }
  std::optional<FastCodec> codec_;
  bool pad_invalid_ = true;
};

action_codecs::BeastOptions beast_options(const Config& config) {
  return {.control_points = static_cast<int>(config.integer("beast.control_points")),
          .degree = static_cast<int>(config.integer("beast.degree")),
          .bins = static_cast<int>(config.integer("beast.bins")),
          .ridge = config.real("beast.ridge"),
          .gripper_dimension = static_cast<int>(kContinuousWaypointDims - 1)};
}

// Fixed-length sequences of bins, whose fitted state is the bins' bounds: BEAST's
// control points and the per-dimension bins.
template <typename Codec>
class BinnedTokenizer : public ChunkTokenizer {
 public:
  int64_t vocabulary() const override { return codec().quantizer().bins(); }
  bool variable_length() const override { return false; }
  std::vector<int> encode(const Eigen::MatrixXd& chunk) const override { return codec().encode(chunk); }
  std::optional<Eigen::MatrixXd> decode(const std::vector<int>& tokens) const override { return codec().decode(tokens); }
  void save(torch::serialize::OutputArchive& archive) const override {
    write_bounds(archive, codec().quantizer().low(), codec().quantizer().high());
  }

 protected:
  const Codec& codec() const {
    if (!codec_) throw std::logic_error("the tokenizer is used before fit() or load()");
    return *codec_;
  }
  std::optional<Codec> codec_;
};

class BeastTokenizer final : public BinnedTokenizer<BeastCodec> {
 public:
  void fit(const std::vector<Eigen::MatrixXd>& chunks, const Config& config) override {
    if (config.integer("beast.control_points") <= config.integer("beast.degree")) {
      throw ConfigError("beast.control_points", "beast.control_points must exceed beast.degree");
    }
    const auto waypoints = chunks.empty() ? 0 : chunks.front().rows();
    if (config.integer("beast.control_points") > waypoints) {
      throw ConfigError("beast.control_points", "beast.control_points=" + std::to_string(config.integer("beast.control_points")) +
                                                    " exceeds the " + std::to_string(waypoints) +
                                                    " waypoints of a tokenized chunk (tokens.waypoints)");
    }
    codec_ = BeastCodec::fit(chunks, beast_options(config));
  }
  void load(torch::serialize::InputArchive& archive, const Config& config, Eigen::Index waypoints) override {
    auto [low, high] = read_bounds(archive);
    const auto options = beast_options(config);
    codec_.emplace(waypoints, options, UniformQuantizer(std::move(low), std::move(high), options.bins));
  }
};

class BinsTokenizer final : public BinnedTokenizer<BinsCodec> {
 public:
  void fit(const std::vector<Eigen::MatrixXd>& chunks, const Config& config) override {
    codec_ = BinsCodec::fit(chunks, static_cast<int>(config.integer("bins.count")));
  }
  void load(torch::serialize::InputArchive& archive, const Config& config, Eigen::Index waypoints) override {
    auto [low, high] = read_bounds(archive);
    codec_.emplace(waypoints, UniformQuantizer(std::move(low), std::move(high), static_cast<int>(config.integer("bins.count"))));
  }
};

}  // namespace

TokenPolicyVariant fast_variant() {
  return {"fast", [] { return std::make_unique<FastTokenizer>(); },
          [](ConfigSchema& schema) {
            schema.real("fast.scale", 10.0, 1e-3, 1e4, "DCT coefficients are multiplied by this before rounding");
            schema.integer("fast.vocabulary", 1024, 2.0, 65536.0, "byte-pair vocabulary, the coefficient symbols included");
            schema.integer("fast.bpe_chunks", 1000, 1.0, 1e7,
                           "training chunks (evenly spaced) the byte-pair merges are learnt on");
            schema.choice("fast.invalid", "pad", {"pad", "hold"},
                          "what a sequence that does not decode executes: its coefficients cut or padded with "
                          "zeros to the chunk's count (pad), or the observed pose (hold)");
          }};
}

TokenPolicyVariant beast_variant() {
  return {"beast", [] { return std::make_unique<BeastTokenizer>(); },
          [](ConfigSchema& schema) {
            schema.integer("beast.control_points", 10, 2.0, 200.0, "B-spline control points per dimension");
            schema.integer("beast.degree", 4, 0.0, 10.0, "B-spline degree of the arm's dimensions (the gripper's is 0)");
            schema.integer("beast.bins", 256, 2.0, 65536.0, "bins per control point, between the training extremes");
            schema.real("beast.ridge", 1e-4, 0.0, 1e3, "ridge weight of the control points' least squares");
          }};
}

TokenPolicyVariant bins_variant() {
  return {"bins", [] { return std::make_unique<BinsTokenizer>(); },
          [](ConfigSchema& schema) {
            schema.integer("bins.count", 256, 2.0, 65536.0, "uniform bins per dimension, between its 1st and 99th percentiles");
          },
          /*executed_waypoints_by_default=*/true};
}

}  // namespace gambench::policy_core
