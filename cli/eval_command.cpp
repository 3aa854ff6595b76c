// texgrid eval EST.tum REF.tum [--json]: a trajectory against a reference in the same frame.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "formats/trajectory.hpp"
#include "localize/eval/eval.hpp"

namespace texgrid::cli {

Command add_eval_command(CLI::App& app, const GlobalOptions& /*global*/) {
  auto* sub = app.add_subcommand("eval", describe_command("eval"));
  struct Options {
    std::string estimate, reference;
    bool json = false;
    localize::EvalConfig config;
  };
  auto opts = std::make_shared<Options>();
  sub->add_option("EST", opts->estimate, "Estimated trajectory (TUM)")->required();
  sub->add_option("REF", opts->reference, "Reference trajectory (TUM), same frame")->required();
  sub->add_option("--max-dt", opts->config.max_dt, "Association tolerance [s]")->capture_default_str();
  sub->add_flag("--json", opts->json, "Print one JSON object on stdout");
  return {sub, [opts] {
            const auto est = formats::read_tum(opts->estimate);
            if (!est) return report(est.error());
            const auto ref = formats::read_tum(opts->reference);
            if (!ref) return report(ref.error());
            const auto e = localize::compare_trajectories(*est, *ref, opts->config);
            if (!e) return report(e.error());
            if (opts->json) {
              const nlohmann::json j = {{"estimate", opts->estimate}, {"reference", opts->reference},
                                        {"matched", e->matched}, {"unmatched", e->unmatched},
                                        {"mean_xy_m", e->mean_xy}, {"max_xy_m", e->max_xy},
                                        {"ate_rmse_m", e->ate_rmse}, {"final_xy_m", e->final_xy},
                                        {"mean_heading_deg", e->mean_heading_deg}, {"max_heading_deg", e->max_heading_deg}};
              std::cout << j.dump() << "\n";
              return 0;
            }
            std::cout << fmt::format(
                "matched:   {} ({} unmatched)\nmean xy:   {:.3f} m\nmax xy:    {:.3f} m\nATE RMSE:  {:.3f} m\n"
                "final xy:  {:.3f} m\nheading:   {:.2f} deg mean, {:.2f} deg max\n",
                e->matched, e->unmatched, e->mean_xy, e->max_xy, e->ate_rmse, e->final_xy, e->mean_heading_deg,
                e->max_heading_deg);
            return 0;
          }};
}

}  // namespace texgrid::cli
