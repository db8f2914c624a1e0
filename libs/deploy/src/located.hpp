#pragma once
// A parsed deployment message with the lines its fields came from, for errors that name them.
#include <deploy/deployment.hpp>

#include "msk/deploy.pb.h"

#include <google/protobuf/text_format.h>

#include <string>

namespace msk::deploy::detail {

/// The line (1-based) of field `name` of the message whose parse locations are `tree`
/// (element `index` of a repeated field), else `fallback`.
int line_of(const google::protobuf::TextFormat::ParseInfoTree* tree, const google::protobuf::Message& message,
            const std::string& name, int index, int fallback);

/// The locations of element `index` of the repeated message field `name`, or null.
const google::protobuf::TextFormat::ParseInfoTree* nested(const google::protobuf::TextFormat::ParseInfoTree* tree,
                                                          const google::protobuf::Message& message,
                                                          const std::string& name, int index);

/// Checks the parsed deployment `d` as a whole and converts it; `folder` is ${deploy}.
/// \throws DeploymentError naming `file` and the line of the first fault.
Deployment validate(const msk::deploy::proto::Deployment& d, const google::protobuf::TextFormat::ParseInfoTree& tree,
                    const std::filesystem::path& file, const ReadOptions& options);

}  // namespace msk::deploy::detail
