// Campaigns (campaign/; docs/campaigns.md): a manifest's runs and a results file as Python
// structures.  Each run and result is the dict of its documented JSON line (the library's
// own writer, then json.loads), so every field the schema has arrives, the world's included.
#include <nanobind/stl/string.h>

#include "bindings.hpp"
#include "hexplorer/campaign/manifest.hpp"
#include "hexplorer/campaign/results.hpp"

namespace hexplorer::python {

void bind_campaign(nb::module_& m) {
  m.def(
      "read_manifest",
      [](const std::string& path) {
        std::vector<campaign::Run> runs;
        std::string why;
        if (!campaign::load_manifest(path, runs, &why)) throw Error(why);
        nb::object loads = nb::module_::import_("json").attr("loads");
        nb::list out;
        for (const campaign::Run& r : runs) {
          nb::dict d = nb::cast<nb::dict>(loads(campaign::run_to_json(r)));
          d["line"] = r.line;
          out.append(d);
        }
        return out;
      },
      nb::arg("path"),
      "A campaign manifest (JSON Lines) as a list of dicts, one a run with the schema's keys (id, backend, "
      "duration [s], start, commands, world, faults, seed) and its manifest line. A bad field raises "
      "hexplorer.Error with 'file:line: field 'f': reason'.");
  m.def(
      "read_results",
      [](const std::string& path) {
        std::vector<campaign::Result> results;
        std::size_t torn = 0;
        std::string why;
        if (!campaign::load_results(path, results, &torn, &why)) throw Error(why);
        nb::object loads = nb::module_::import_("json").attr("loads");
        nb::list out;
        for (const campaign::Result& r : results) out.append(loads(campaign::result_to_json(r)));
        return nb::make_tuple(out, torn);
      },
      nb::arg("path"),
      "A campaign's results file as (list of dicts, torn_bytes): one dict a finished run (id, exit, wall_s, cpu_s, "
      "report, files, run, ...); torn_bytes is the length of an unfinished last line left out (0: none).");
}

}  // namespace hexplorer::python
