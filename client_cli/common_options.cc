#include "common_options.h"

#include <cmath>

#include <unistd.h>

#include <climits>

namespace coilsim::cli {

std::vector<OptionSpec> CommonOptionSpecs() {
  return {
      {"domain", "N", "DDS domain id, 0..232 (default 0)"},
      {"session", "NAME", "session name (default \"default\")"},
      {"transport", "T", "loopback (this machine only) or lan (default loopback)"},
      {"client-id", "ID", "identity sent with commands (default cli-<hostname>-<pid>)"},
  };
}

CommonOptions ReadCommonOptions(const ParsedArgs& args) {
  CommonOptions options;
  if (const auto domain = args.Value("domain")) {
    options.domain = static_cast<int>(ParseInteger(*domain, "--domain", 0, 232));
  }
  if (const auto session = args.Value("session")) {
    if (session->empty()) throw UsageError("--session: the session name must not be empty");
    options.session = *session;
  }
  if (const auto transport = args.Value("transport")) {
    if (!dds::ParseTransport(*transport, &options.transport)) {
      throw UsageError("--transport: expected loopback or lan, got '" + *transport + "'");
    }
  }
  options.client_id = args.Value("client-id").value_or(DefaultClientId());
  if (options.client_id.empty()) throw UsageError("--client-id: the client id must not be empty");
  return options;
}

std::optional<std::chrono::steady_clock::time_point> ReadDeadline(const ParsedArgs& args, const std::string& name) {
  const auto text = args.Value(name);
  if (!text) return std::nullopt;
  const double seconds = ParseNumber(*text, "--" + name);
  if (!std::isfinite(seconds) || seconds < 0.0) {
    throw UsageError("--" + name + ": expected a finite number of seconds >= 0, got '" + *text + "'");
  }
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
}

std::string DefaultClientId() {
  char host[HOST_NAME_MAX + 1] = {};
  if (gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
  const std::string hostname = host[0] != '\0' ? host : "unknown";
  return "cli-" + hostname + "-" + std::to_string(getpid());
}

std::unique_ptr<dds::Node> OpenNode(const CommonOptions& options, const std::string& role) {
  dds::ParticipantOptions participant;
  participant.name = role + "/" + options.client_id;
  participant.transport = options.transport;
  return std::make_unique<dds::Node>(options.domain, options.session, participant);
}

}  // namespace coilsim::cli
