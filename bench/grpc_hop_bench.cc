// grpc_hop_bench: what a load-balancer hop costs. Sends sequential grpc.health.v1.Health/Check calls, each on
// one kept-open channel per target, and prints latency percentiles and calls per second for every target —
// e.g. a replica directly and the same replicas through nginx (scripts/cluster-up.sh prints both).
//   grpc_hop_bench [--calls N] TARGET...
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "bench/support/flag_values.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace {

using Clock = std::chrono::steady_clock;

double Percentile(std::vector<double>& sorted_us, double p) {
  const size_t index = std::min(sorted_us.size() - 1, static_cast<size_t>(p * static_cast<double>(sorted_us.size())));
  return sorted_us[index];
}

// Returns false when a call fails (the figures would be meaningless).
bool Measure(const std::string& target, int calls) {
  auto stub = grpc::health::v1::Health::NewStub(grpc::CreateChannel(target, grpc::InsecureChannelCredentials()));
  std::vector<double> micros;
  micros.reserve(static_cast<size_t>(calls));
  const int warmup = std::max(10, calls / 20);  // connection set-up and first-call costs are not the hop's
  const auto start = Clock::now();
  for (int i = 0; i < warmup + calls; ++i) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    grpc::health::v1::HealthCheckResponse response;
    const auto before = Clock::now();
    const grpc::Status status = stub->Check(&context, grpc::health::v1::HealthCheckRequest(), &response);
    const auto after = Clock::now();
    if (!status.ok()) {
      std::fprintf(stderr, "grpc_hop_bench: %s: call %d: %s\n", target.c_str(), i, status.error_message().c_str());
      return false;
    }
    if (i >= warmup) micros.push_back(std::chrono::duration<double, std::micro>(after - before).count());
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  std::sort(micros.begin(), micros.end());
  std::printf("%-22s calls=%d  p50=%7.1f us  p90=%7.1f us  p99=%7.1f us  max=%8.1f us  %7.0f calls/s\n", target.c_str(),
              calls, Percentile(micros, 0.50), Percentile(micros, 0.90), Percentile(micros, 0.99), micros.back(),
              static_cast<double>(warmup + calls) / seconds);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  int calls = 2000;
  const std::optional<sgplan::bench::FlagValues> flags =
      sgplan::bench::FlagValues::Parse("grpc_hop_bench", argc, argv, {"calls"}, {"help"}, /*positionals=*/true);
  if (!flags || flags->Has("help") || !flags->GetInt("calls", &calls, "an integer > 0", [](int n) { return n > 0; }) ||
      flags->positionals().empty()) {
    std::fprintf(stderr, "usage: grpc_hop_bench [--calls N] TARGET...\n");
    return 2;
  }
  const std::vector<std::string>& targets = flags->positionals();
  bool ok = true;
  for (const std::string& target : targets) ok = Measure(target, calls) && ok;
  return ok ? 0 : 1;
}
