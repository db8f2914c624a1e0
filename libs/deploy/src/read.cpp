#include <deploy/deployment.hpp>

#include "located.hpp"

#include <prototext/parse.hpp>

#include <fstream>
#include <sstream>

namespace msk::deploy {
namespace {

std::string describe(const std::filesystem::path& file, int line, const std::string& message) {
  return file.string() + ":" + std::to_string(line) + ": " + message;
}

}  // namespace

DeploymentError::DeploymentError(const std::string& file, int line, const std::string& message)
    : std::runtime_error(describe(file, line, message)), file_(file), line_(line), message_(message) {}

double RestartPolicy::delay_s(uint32_t restart) const noexcept {
  double delay = backoff_s;
  for (uint32_t k = 1; k < restart && delay < max_backoff_s; ++k) delay *= 2;
  return delay < max_backoff_s ? delay : max_backoff_s;
}

const char* to_string(RestartPolicy::Kind kind) noexcept {
  switch (kind) {
    case RestartPolicy::Kind::never:
      return "never";
    case RestartPolicy::Kind::on_failure:
      return "on-failure";
    case RestartPolicy::Kind::always:
      return "always";
  }
  return "unknown";
}

const ServiceSpec* Deployment::find_service(const std::string& service) const {
  for (const auto& s : services)
    if (s.name == service) return &s;
  return nullptr;
}

const HostSpec* Deployment::find_host(const std::string& host) const {
  for (const auto& h : hosts)
    if (h.name == host) return &h;
  return nullptr;
}

std::vector<const ServiceSpec*> Deployment::services_on(const std::string& host) const {
  std::vector<const ServiceSpec*> out;
  for (const auto& s : services)
    if (s.host == host) out.push_back(&s);
  return out;
}

std::vector<std::string> service_environment(const Deployment& deployment, const ServiceSpec& service) {
  std::vector<std::string> env{"MSK_DDS_VENDOR=" + service.vendor,
                               "MSK_DDS_DOMAIN=" + std::to_string(deployment.domain),
                               "MSK_SERVICE_NAME=" + service.name, "MSK_HOST_NAME=" + service.host};
  if (!service.config.empty()) env.push_back("MSK_DDS_CONFIG=" + service.config.string());
  if (!deployment.partition.empty()) env.push_back("MSK_DDS_PARTITION=" + deployment.partition);
  if (!deployment.stream_mode.empty()) env.push_back("MSK_STREAM_MODE=" + deployment.stream_mode);
  if (deployment.exclusive_streams) env.push_back("MSK_STREAM_OWNERSHIP=exclusive");
  if (!deployment.security_dir.empty())
    env.push_back("MSK_DDS_SECURITY=" + (deployment.security_dir / service.name).string());
  env.insert(env.end(), service.env.begin(), service.env.end());
  return env;
}

Deployment parse_deployment(const std::string& text, const std::filesystem::path& file, const ReadOptions& options) {
  const auto absolute = std::filesystem::absolute(file).lexically_normal();
  proto::Deployment d;
  google::protobuf::TextFormat::ParseInfoTree tree;
  if (const auto error = prototext::parse(text, d, &tree))
    throw DeploymentError(absolute.string(), error->line, "not a msk.deploy.proto.Deployment: " + error->message);
  return detail::validate(d, tree, absolute, options);
}

Deployment read_deployment(const std::filesystem::path& path, const ReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DeploymentError(path.string(), 0, "cannot read the deployment file");
  std::ostringstream s;
  s << in.rdbuf();
  return parse_deployment(s.str(), path, options);
}

}  // namespace msk::deploy
