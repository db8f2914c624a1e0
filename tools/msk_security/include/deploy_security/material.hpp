#pragma once
/// \file The DDS Security material of a deployment, as msk-security writes it:
///   DIR/ca/            the identity and permissions CAs (certificates and keys; stays with the admin)
///   DIR/governance.p7s the signed governance
///   DIR/NAME/          one identity folder per service instance and tool identity
///                      (security::files_in: its certificate, key, permissions, both CA
///                      certificates and the governance): what is copied to the host running NAME.
#include <deploy/deployment.hpp>
#include <deploy/programs.hpp>
#include <security/documents.hpp>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace msk::deploy_security {

/// One participant identity of a deployment.
struct Identity {
  std::string name;    ///< the folder and the certificate's CN: the service instance, or a tool's
  std::string vendor;  ///< "cyclone" or "fastdds": decides the subject (see subject_for)
  deploy::TopicAccess access;
};

/// The identities of `deployment`: every service instance, and the tools' for each vendor:
/// launcher-cyclone, launcher-fastdds (msk-launch run), monitor-cyclone, monitor-fastdds
/// (msk-launch status and wait: status/* only).
std::vector<Identity> deployment_identities(const deploy::Deployment& deployment);

/// The identity of a participant outside the deployment's services that acts as `role`: a
/// program of the deployment (its permissions as a service of it; "msk-bag play" or "msk-bag
/// record" for the player or recorder), "monitor", "operator" (msk-bag control) or "launcher".
/// \throws std::invalid_argument for another role or vendor.
Identity identity_as(const deploy::Deployment& deployment, const std::string& name, const std::string& role,
                     const std::string& vendor);

/// The certificate subject of identity `name` on `vendor`: "CN=name,OU=vendor-N,O=MSK,C=DE"
/// with the smallest N that makes the first bit of SHA-256(subject DER) 0 for Cyclone and 1
/// for Fast DDS. Cyclone DDS 0.10 and Fast DDS 2.9 authenticate each other only when the
/// Cyclone side starts the handshake, and the side whose subject digest is lower starts.
std::string subject_for(const std::string& name, const std::string& vendor);

/// The governance of `deployment`: its domain; no unauthenticated participant; discovery and
/// liveliness encrypted, every message signed; data and metadata of the patient topics
/// (model/*, motion/*, muscle/*) and of every other topic encrypted, status/* encrypted
/// with signed metadata (Fast DDS 2.9.1 drops a status sample with figures under data SIGN);
/// the private sertype probe topics of a Cyclone serialized writer open to every identity.
security::Governance governance_for(const deploy::Deployment& deployment);

/// How long what create() and issue() write stays valid.
struct Lifetime {
  std::chrono::hours identities{24 * 365};      ///< identity certificates and permissions
  std::chrono::hours authorities{24 * 365 * 10};  ///< the CAs and the governance
};

/// Writes the whole material of `deployment` into `dir` (created; private keys mode 0600,
/// the ca folder 0700). \throws std::runtime_error when dir/ca exists and !replace, or a file
/// cannot be written.
void create(const deploy::Deployment& deployment, const std::filesystem::path& dir, const Lifetime& lifetime = {},
            bool replace = false);

/// (Re)issues one identity in `dir` with the CAs there: a new key, certificate and
/// permissions; the other identities stay as they are and keep working (they trust the CA,
/// not the certificate). \throws security::SecurityError when the CAs cannot be read.
void issue(const deploy::Deployment& deployment, const std::filesystem::path& dir, const Identity& identity,
           const Lifetime& lifetime = {});

/// The identity called `name` among deployment_identities(). \throws std::invalid_argument.
Identity find_identity(const deploy::Deployment& deployment, const std::string& name);

}  // namespace msk::deploy_security
