// `legbench arm REQUEST_ID`: an operator on the bench host lets a requested run start
// (bench/service/arm_socket.h, docs/service.md "Operator arm").

#include <cstdio>
#include <memory>
#include <string>

#include <legbench/bench/commands/command.h>
#include <legbench/bench/service/arm_socket.h>

namespace legbench::commands {

namespace {

struct ArmOptions {
  std::string request_id;
  std::string socket;
};

int arm(const ArmOptions& o) {
  const std::string socket = o.socket.empty() ? service::default_arm_socket() : o.socket;
  const std::string refused = service::request_arm(socket, o.request_id);
  if (!refused.empty()) {
    std::fprintf(stderr, "legbench arm: %s\n", refused.c_str());
    return kExitBadInput;
  }
  std::printf("armed %s: it starts when its turn comes (within the arm's 60 s)\n", o.request_id.c_str());
  return kExitOk;
}

}  // namespace

void register_arm_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<ArmOptions>();
  CLI::App* arm_app = app.add_subcommand(
      "arm", "On the bench host: arm a requested run, so that the bench service (`legbench serve` on a real bench, or "
             "with --require-arm) starts it. Only the service's user, root, or members of its arm group may; an arm "
             "not used within 60 s lapses.");
  arm_app->add_option("request", options->request_id, "The request's id, as `legbench status` lists it in the queue")
      ->required()
      ->type_name("REQUEST_ID");
  arm_app->add_option("--socket", options->socket,
                      "The service's arm socket (default /run/legbench/arm.sock as root, else /tmp/legbench-arm-UID.sock)")
      ->type_name("PATH");
  arm_app->footer("Exit status: 0 armed, 2 refused (the reason is printed) or no service on the socket.");
  arm_app->callback([options, &context] { context.exit_code = arm(*options); });
}

}  // namespace legbench::commands
