#include "engine/scene/scene_network.h"

#include <cmath>
#include <filesystem>

#include "network/trace_io.h"

namespace twin::engine {

using network::DelayModelConfig;

DelayModelConfig ReadDelayModel(const SceneNode& n, const std::string& scene_dir, const std::string& default_channel) {
  using K = DelayModelConfig::Kind;
  DelayModelConfig c;
  const std::string model =
      n.Enum("model", {"constant", "uniform", "pattern", "truncated_normal", "lognormal", "histogram", "replay"});
  if (model == "constant") {
    n.AllowKeys({"model", "value_s"});
    c.kind = K::kConstant;
    c.value_s = n.NonNegativeDouble("value_s");
  } else if (model == "uniform") {
    n.AllowKeys({"model", "min_s", "max_s"});
    c.kind = K::kUniform;
    c.min_s = n.NonNegativeDouble("min_s");
    c.max_s = n.NonNegativeDouble("max_s");
    if (c.max_s < c.min_s) n.Child("max_s").Fail("must be ≥ min_s");
  } else if (model == "pattern") {
    n.AllowKeys({"model", "values_s"});
    c.kind = K::kPattern;
    c.values_s = n.Child("values_s").AsDoubleList();
    if (c.values_s.empty()) n.Child("values_s").Fail("needs at least one value");
    for (size_t i = 0; i < c.values_s.size(); ++i)
      if (c.values_s[i] < 0) n.Child("values_s").At(i).Fail("a delay must be ≥ 0");
  } else if (model == "truncated_normal" || model == "lognormal") {
    n.AllowKeys({"model", "mean_s", "std_s", "min_s", "max_s"});
    c.kind = model == "lognormal" ? K::kLogNormal : K::kTruncatedNormal;
    c.mean_s = model == "lognormal" ? n.PositiveDouble("mean_s") : n.Double("mean_s");
    c.std_s = n.PositiveDouble("std_s");
    c.min_s = n.NonNegativeDouble("min_s", 0.0);
    if (model == "truncated_normal") {
      c.max_s = n.PositiveDouble("max_s");
    } else if (n.Has("max_s")) {
      c.max_s = n.PositiveDouble("max_s");
    }
    if (!(c.max_s > c.min_s)) n.Child("max_s").Fail("must be > min_s");
  } else if (model == "histogram") {
    n.AllowKeys({"model", "edges_s", "weights"});
    c.kind = K::kHistogram;
    c.edges_s = n.Child("edges_s").AsDoubleList();
    c.weights = n.Child("weights").AsDoubleList();
  } else {
    n.AllowKeys({"model", "file", "channel"});
    c.kind = K::kReplay;
    std::filesystem::path file = n.Child("file").AsString();
    if (file.is_relative() && !scene_dir.empty()) file = std::filesystem::path(scene_dir) / file;
    const std::string channel = n.Has("channel") ? n.Child("channel").AsString() : default_channel;
    c.trace_file = std::filesystem::absolute(file).lexically_normal().string();
    c.trace_channel = channel;
    try {
      c.trace = std::make_shared<network::Trace>(network::ReadTraceCsv(file.string(), channel));
    } catch (const network::NetworkError& e) {
      n.Child("file").Fail(e.what());
    }
  }
  try {
    network::MakeDelayModel(c);
  } catch (const network::NetworkError& e) {
    n.Fail(e.what());
  }
  return c;
}

namespace {

LinkConfig ReadLink(const SceneNode& n, const std::string& scene_dir, const std::string& name, bool actuator_side) {
  LinkConfig link;
  if (actuator_side) {
    n.AllowKeys({"delay", "jitter", "loss_probability", "burst", "ordering"});
    const std::string ordering = n.Enum("ordering", {"reject_stale", "fifo"}, "reject_stale");
    link.channel.ordering = ordering == "fifo" ? network::Ordering::kFifo : network::Ordering::kAsSent;
    link.receiver = ordering == "fifo" ? network::ReceiverPolicy::kAcceptAll : network::ReceiverPolicy::kRejectStale;
  } else {
    n.AllowKeys({"delay", "jitter", "loss_probability", "burst", "receiver"});
    const std::string receiver = n.Enum("receiver", {"reject_stale", "accept_all"}, "reject_stale");
    link.receiver = receiver == "accept_all" ? network::ReceiverPolicy::kAcceptAll : network::ReceiverPolicy::kRejectStale;
  }
  if (auto d = n.Optional("delay")) link.channel.delay = ReadDelayModel(*d, scene_dir, name);
  if (auto j = n.Optional("jitter")) link.channel.jitter = ReadDelayModel(*j, scene_dir, name);
  link.channel.loss_probability = n.DoubleIn("loss_probability", 0.0, 1.0, 0.0);
  if (auto b = n.Optional("burst")) {
    b->AllowKeys({"p_good_to_bad", "p_bad_to_good", "loss_good", "loss_bad", "congestion_delay_s"});
    network::GilbertElliottConfig& g = link.channel.burst;
    g.enabled = true;
    g.p_good_to_bad = b->DoubleIn("p_good_to_bad", 0.0, 1.0);
    g.p_bad_to_good = b->DoubleIn("p_bad_to_good", 0.0, 1.0);
    g.loss_good = b->DoubleIn("loss_good", 0.0, 1.0, 0.0);
    g.loss_bad = b->DoubleIn("loss_bad", 0.0, 1.0, 0.0);
    g.congestion_delay_s = b->NonNegativeDouble("congestion_delay_s", 0.0);
  }
  if (link.channel.delay.kind == DelayModelConfig::Kind::kReplay &&
      (link.channel.jitter || link.channel.loss_probability > 0 || link.channel.burst.enabled)) {
    n.Fail("a replayed delay already holds jitter and loss: leave out jitter, loss_probability and burst");
  }
  return link;
}

}  // namespace

NetworkConfig ReadNetwork(const SceneNode& n, const std::string& scene_dir) {
  n.AllowKeys({kSensorToController, kControllerToActuator});
  NetworkConfig net;
  if (auto s = n.Optional(kSensorToController)) net.sensor_to_controller = ReadLink(*s, scene_dir, kSensorToController, false);
  if (auto a = n.Optional(kControllerToActuator)) {
    net.controller_to_actuator = ReadLink(*a, scene_dir, kControllerToActuator, true);
  }
  return net;
}

}  // namespace twin::engine

namespace twin::engine {

nlohmann::json DelayModelToJson(const DelayModelConfig& c) {
  using K = DelayModelConfig::Kind;
  switch (c.kind) {
    case K::kConstant: return {{"model", "constant"}, {"value_s", c.value_s}};
    case K::kUniform: return {{"model", "uniform"}, {"min_s", c.min_s}, {"max_s", c.max_s}};
    case K::kPattern: return {{"model", "pattern"}, {"values_s", c.values_s}};
    case K::kTruncatedNormal:
    case K::kLogNormal: {
      nlohmann::json j = {{"model", c.kind == K::kLogNormal ? "lognormal" : "truncated_normal"},
                          {"mean_s", c.mean_s}, {"std_s", c.std_s}, {"min_s", c.min_s}};
      if (std::isfinite(c.max_s)) j["max_s"] = c.max_s;  // an unbounded lognormal has none
      return j;
    }
    case K::kHistogram: return {{"model", "histogram"}, {"edges_s", c.edges_s}, {"weights", c.weights}};
    case K::kReplay: return {{"model", "replay"}, {"file", c.trace_file}, {"channel", c.trace_channel}};
  }
  return nullptr;
}

namespace {
nlohmann::json LinkToJson(const LinkConfig& l, bool actuator_side) {
  nlohmann::json j = {{"delay", DelayModelToJson(l.channel.delay)}, {"loss_probability", l.channel.loss_probability}};
  if (l.channel.jitter) j["jitter"] = DelayModelToJson(*l.channel.jitter);
  if (l.channel.burst.enabled) {
    const auto& b = l.channel.burst;
    j["burst"] = {{"p_good_to_bad", b.p_good_to_bad}, {"p_bad_to_good", b.p_bad_to_good}, {"loss_good", b.loss_good},
                  {"loss_bad", b.loss_bad}, {"congestion_delay_s", b.congestion_delay_s}};
  }
  if (actuator_side) {
    j["ordering"] = l.channel.ordering == network::Ordering::kFifo ? "fifo" : "reject_stale";
  } else {
    j["receiver"] = l.receiver == network::ReceiverPolicy::kAcceptAll ? "accept_all" : "reject_stale";
  }
  return j;
}
}  // namespace

nlohmann::json NetworkToJson(const NetworkConfig& net) {
  return {{kSensorToController, LinkToJson(net.sensor_to_controller, false)},
          {kControllerToActuator, LinkToJson(net.controller_to_actuator, true)}};
}

}  // namespace twin::engine
