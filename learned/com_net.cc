#include "learned/com_net.h"

#include <torch/nn.h>
#include <torch/optim.h>
#include <torch/serialize.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <random>
#include <sstream>

#include "analyzer/com_estimate.h"
#include "analyzer/command_files.h"
#include "analyzer/error.h"
#include "analyzer/gripper.h"
#include "analyzer/seed.h"

namespace graspscore {
namespace {

constexpr double kScaleM = 0.1;     // network coordinates are metres / kScaleM
constexpr int kChannels = 5;        // (p − ref) / s, z / s, is_table
constexpr double kTableMarginM = 0.03;

// Per point: three shared layers; the max over every point (object and table) is the global
// feature; each object point's first-layer feature with the global one gives its estimate.
struct ComNetImpl : torch::nn::Module {
  torch::nn::Linear p1{nullptr}, p2{nullptr}, p3{nullptr}, h1{nullptr}, h2{nullptr}, h3{nullptr};
  ComNetImpl() {
    p1 = register_module("p1", torch::nn::Linear(kChannels, 32));
    p2 = register_module("p2", torch::nn::Linear(32, 64));
    p3 = register_module("p3", torch::nn::Linear(64, 256));
    h1 = register_module("h1", torch::nn::Linear(32 + 256, 128));
    h2 = register_module("h2", torch::nn::Linear(128, 32));
    h3 = register_module("h3", torch::nn::Linear(32, 3));
  }
  // x: [B, N, kChannels] → [B, N, 3]: every point's estimate of (com − ref) / s.
  torch::Tensor forward(const torch::Tensor& x) {
    const torch::Tensor f1 = torch::relu(p1->forward(x));
    const torch::Tensor f3 = torch::relu(p3->forward(torch::relu(p2->forward(f1))));
    const torch::Tensor global = std::get<0>(f3.max(1, true)).expand({-1, x.size(1), -1});
    const torch::Tensor h = torch::relu(h1->forward(torch::cat({f1, global}, 2)));
    return h3->forward(torch::relu(h2->forward(h)));
  }
};
TORCH_MODULE(ComNet);

// v turned about z by the angle whose cosine and sine are c and s.
Eigen::Vector3d TurnedAboutZ(const Eigen::Vector3d& v, double c, double s) {
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

// A row of three of a float tensor as a vector.
Eigen::Vector3d Vec3Of(const torch::Tensor& row) {
  return {row[0].item<double>(), row[1].item<double>(), row[2].item<double>()};
}

// A cloud as the network sees it: reference point (the geometric estimate) and input features.
struct Prepared {
  Eigen::Vector3d ref_W;
  std::vector<Eigen::Vector3d> object;  // (p − ref) / s, every point
  double radius = 0.0;                  // of the footprint about ref, network units
};

Prepared Prepare(const std::vector<Eigen::Vector3d>& cloud_W, const std::string& where) {
  Prepared p;
  p.ref_W = GeometricCom(cloud_W, GeometricComParams{}, where);
  p.object.reserve(cloud_W.size());
  for (const Eigen::Vector3d& q : cloud_W) {
    p.object.push_back((q - p.ref_W) / kScaleM);
    p.radius = std::max(p.radius, p.object.back().head<2>().norm());
  }
  p.radius += kTableMarginM / kScaleM;
  return p;
}

// Fills one example's rows of the input [N, kChannels]: kComNetObjectPoints object points drawn
// by rng, turned by angle about z through ref, then the imagined table's points (a sunflower
// disc on z = 0 under the footprint).
void Fill(const Prepared& p, double angle, std::mt19937_64& rng, float* out) {
  const double c = std::cos(angle), s = std::sin(angle), ref_z = p.ref_W.z() / kScaleM;
  std::uniform_int_distribution<std::size_t> pick(0, p.object.size() - 1);
  for (int i = 0; i < kComNetObjectPoints; ++i, out += kChannels) {
    const Eigen::Vector3d& q = p.object[pick(rng)];
    const Eigen::Vector3d t = TurnedAboutZ(q, c, s);
    out[0] = static_cast<float>(t.x());
    out[1] = static_cast<float>(t.y());
    out[2] = static_cast<float>(t.z());
    out[3] = static_cast<float>(q.z() + ref_z);
    out[4] = 0.0f;
  }
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < kComNetTablePoints; ++i, out += kChannels) {
    const double r = p.radius * std::sqrt((i + 0.5) / kComNetTablePoints), a = i * golden;
    out[0] = static_cast<float>(r * std::cos(a));
    out[1] = static_cast<float>(r * std::sin(a));
    out[2] = static_cast<float>(-ref_z);
    out[3] = 0.0f;
    out[4] = 1.0f;
  }
}

constexpr int kPointsPerExample = kComNetObjectPoints + kComNetTablePoints;

torch::Tensor Inputs(const std::vector<const Prepared*>& examples, const std::vector<double>& angles,
                     std::mt19937_64& rng) {
  torch::Tensor x = torch::empty({static_cast<long>(examples.size()), kPointsPerExample, kChannels});
  float* data = x.data_ptr<float>();
  for (std::size_t b = 0; b < examples.size(); ++b)
    Fill(*examples[b], angles[b], rng, data + b * kPointsPerExample * kChannels);
  return x;
}

// The mean of the object points' estimates, [B, 3].
torch::Tensor ObjectMean(const torch::Tensor& y) {
  return y.narrow(1, 0, kComNetObjectPoints).mean(1);
}

}  // namespace

struct LearnedComEstimator::Impl {
  ComNet net;
};

LearnedComEstimator::LearnedComEstimator(std::uint64_t seed) : impl_(std::make_shared<Impl>()) {
  torch::manual_seed(seed);
  impl_->net = ComNet();
}

int LearnedComEstimator::Parameters() const {
  long n = 0;
  for (const torch::Tensor& t : impl_->net->parameters()) n += t.numel();
  return static_cast<int>(n);
}

LearnedComEstimator LearnedComEstimator::Load(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) ThrowInput(path, "weights", "no such file");
  RecordInput(path);
  LearnedComEstimator e;
  try {
    torch::load(e.impl_->net, path);
  } catch (const c10::Error& err) {
    ThrowInput(path, "weights", std::string("not the CoM network's weights (") + err.what_without_backtrace() + ")");
  }
  e.impl_->net->eval();
  return e;
}

void LearnedComEstimator::Save(const std::string& path) const {
  ClaimOutput(path, "--out");
  torch::save(impl_->net, path);
}

Eigen::Vector3d LearnedComEstimator::Estimate(const std::vector<Eigen::Vector3d>& cloud_W,
                                              const std::string& where) const {
  const Prepared p = Prepare(cloud_W, where);
  // Eight fixed draws of the object points, each turned by another eighth of a turn about z and
  // its estimate turned back, averaged: the same cloud gives the same estimate, and the network's
  // leftover dependence on the cloud's heading averages out.
  constexpr int kDraws = 8;
  std::mt19937_64 rng(0x5eed);
  const std::vector<const Prepared*> examples(kDraws, &p);
  std::vector<double> angles;
  for (int k = 0; k < kDraws; ++k) angles.push_back(2.0 * M_PI * k / kDraws);
  torch::NoGradGuard no_grad;
  const torch::Tensor means = ObjectMean(impl_->net->forward(Inputs(examples, angles, rng)));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < kDraws; ++k) {
    const double a = angles[static_cast<std::size_t>(k)];
    sum += TurnedAboutZ(Vec3Of(means[k]), std::cos(a), -std::sin(a));  // turned back
  }
  return p.ref_W + kScaleM * sum / kDraws;
}

namespace {

struct Split {
  std::vector<std::size_t> train, validation;
};

Split SplitByGroup(const std::vector<ComNetSample>& samples, double share, std::uint64_t seed) {
  Split s;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::uint64_t h = MixSeed(seed ^ MixSeed(static_cast<std::uint64_t>(samples[i].group) + 1));
    const double u = static_cast<double>(h >> 11) * 0x1.0p-53;
    (u < share ? s.validation : s.train).push_back(i);
  }
  if (s.train.empty()) throw InputError("com-train: no training samples after the validation split");
  return s;
}

double ValidationError(ComNet& net, const std::vector<Prepared>& prepared, const std::vector<ComNetSample>& samples,
                       const std::vector<std::size_t>& indices) {
  if (indices.empty()) return std::nan("");
  torch::NoGradGuard no_grad;
  net->eval();
  std::mt19937_64 rng(0x5eed);
  double sum = 0.0;
  for (std::size_t i : indices) {
    const torch::Tensor m = ObjectMean(net->forward(Inputs({&prepared[i]}, {0.0}, rng)))[0];
    const Eigen::Vector3d est = prepared[i].ref_W + kScaleM * Vec3Of(m);
    sum += (est - samples[i].com_W).norm();
  }
  net->train();
  return sum / static_cast<double>(indices.size());
}

// One epoch over the training samples in a seeded order, each turned by a random angle about z.
double TrainEpoch(ComNet& net, torch::optim::Adam& adam, const std::vector<Prepared>& prepared,
                  const std::vector<ComNetSample>& samples, std::vector<std::size_t> order, int batch,
                  std::mt19937_64& rng) {
  std::shuffle(order.begin(), order.end(), rng);
  std::uniform_real_distribution<double> turn(0.0, 2.0 * M_PI);
  double loss_sum = 0.0;
  int batches = 0;
  for (std::size_t start = 0; start < order.size(); start += static_cast<std::size_t>(batch), ++batches) {
    const std::size_t end = std::min(order.size(), start + static_cast<std::size_t>(batch));
    std::vector<const Prepared*> examples;
    std::vector<double> angles;
    torch::Tensor target = torch::empty({static_cast<long>(end - start), 1, 3});
    for (std::size_t k = start; k < end; ++k) {
      const std::size_t i = order[k];
      const double a = turn(rng);
      const Eigen::Vector3d d = TurnedAboutZ((samples[i].com_W - prepared[i].ref_W) / kScaleM, std::cos(a), std::sin(a));
      float* t = target.data_ptr<float>() + (k - start) * 3;
      for (int axis = 0; axis < 3; ++axis) t[axis] = static_cast<float>(d[axis]);
      examples.push_back(&prepared[i]);
      angles.push_back(a);
    }
    const torch::Tensor y = net->forward(Inputs(examples, angles, rng)).narrow(1, 0, kComNetObjectPoints);
    // Dense: every point's estimate; Huber (quadratic within 1 cm), so that the objects whose CoM
    // their densities put far from anything the cloud shows do not dominate.
    const torch::Tensor loss =
        torch::nn::functional::smooth_l1_loss(y, target.expand_as(y), torch::nn::functional::SmoothL1LossFuncOptions().beta(0.1)) * 3.0;
    adam.zero_grad();
    loss.backward();
    adam.step();
    loss_sum += loss.item<double>();
  }
  return loss_sum / std::max(1, batches);
}

}  // namespace

LearnedComEstimator LearnedComEstimator::Train(const std::vector<ComNetSample>& samples,
                                               const ComNetTrainOptions& options, ComNetTrainReport* report) {
  if (options.epochs < 1 || options.batch < 1 || !(options.learning_rate > 0.0))
    throw InputError("com-train: epochs, batch and learning rate must be positive");
  torch::set_num_threads(1);  // the same weights from the same seed, whatever the machine's cores
  const Split split = SplitByGroup(samples, options.validation_share, options.seed);
  std::vector<Prepared> prepared;
  prepared.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
    prepared.push_back(Prepare(samples[i].cloud_W, "training sample " + std::to_string(i)));

  LearnedComEstimator e(options.seed);
  ComNet& net = e.impl_->net;
  net->train();
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(options.learning_rate));
  std::mt19937_64 rng(MixSeed(options.seed));
  ComNetTrainReport r;
  r.train_samples = static_cast<int>(split.train.size());
  r.validation_samples = static_cast<int>(split.validation.size());
  r.parameters = e.Parameters();
  for (std::size_t i : split.validation)
    r.validation_geometric_error_m +=
        (prepared[i].ref_W - samples[i].com_W).norm() / static_cast<double>(split.validation.size());
  const int step = std::max(1, options.epochs / 4);
  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    if (epoch > 0 && epoch % step == 0)
      for (auto& group : adam.param_groups())
        static_cast<torch::optim::AdamOptions&>(group.options()).lr(
            static_cast<torch::optim::AdamOptions&>(group.options()).lr() * 0.5);
    r.train_loss.push_back(TrainEpoch(net, adam, prepared, samples, split.train, options.batch, rng));
    r.validation_error_m.push_back(ValidationError(net, prepared, samples, split.validation));
    if (options.progress) {
      std::ostringstream line;
      line << "epoch " << epoch + 1 << "/" << options.epochs << ": loss " << r.train_loss.back()
           << ", validation mean error " << r.validation_error_m.back() * 1000.0 << " mm (geometric "
           << r.validation_geometric_error_m * 1000.0 << " mm)";
      options.progress(line.str());
    }
  }
  net->eval();
  if (report) *report = r;
  return e;
}

std::string DefaultComNetPath() { return DataDir() + "/learned/com_net.pt"; }

}  // namespace graspscore
