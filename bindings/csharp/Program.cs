// A C# client of the laserseq C API: plans the built-in reference workpiece plateaus38 (as `laserseq plan`
// does with no --contours/--cell) and prints the reference paper's Table 2 metrics and the checker's verdict.
//
//   mono laserseq_csharp.exe [--seed N] [--samples K] [--threads N] [--metrics-out FILE] [--plan-out FILE]
//   mono laserseq_csharp.exe --self-test SHEET_CELL SHEET_CONTOURS
//
// --metrics-out writes the plan's named metrics, one "name value" line each (round-trip precision), and the
// processing order as "sequence id id ..."; tests/csharp compares them with the plan file of the tool.
// --self-test exercises the bindings' error paths, progress, cancellation and a small plan of the sheet.
// Exit 0 on success, 1 on a failure (named on stderr).

using System;
using System.Collections.Generic;
using System.Globalization;
using System.IO;
using System.Text;
using System.Threading;
using Laserseq;

static class Program {
  static int Main(string[] args) {
    try {
      if (args.Length > 0 && args[0] == "--self-test") {
        if (args.Length != 3) throw new ArgumentException("--self-test needs the sheet's cell and contour files");
        return SelfTest.Run(args[1], args[2]);
      }
      return PlanPlateaus(args);
    } catch (LaserseqException e) {
      Console.Error.WriteLine("laserseq_csharp: {0}: {1}", e.Status, e.Message);
      return 1;
    } catch (Exception e) {
      Console.Error.WriteLine("laserseq_csharp: {0}", e);
      return 1;
    }
  }

  static int PlanPlateaus(string[] args) {
    ulong seed = 1;
    long samples = 0, threads = -1;
    string metricsOut = null, planOut = null;
    for (int i = 0; i < args.Length; ++i) {
      string value = i + 1 < args.Length ? args[i + 1] : null;
      if (value == null) throw new ArgumentException(args[i] + ": a value must follow (see the usage in Program.cs)");
      switch (args[i]) {
        case "--seed": seed = ulong.Parse(value, CultureInfo.InvariantCulture); ++i; break;
        case "--samples": samples = long.Parse(value, CultureInfo.InvariantCulture); ++i; break;
        case "--threads": threads = long.Parse(value, CultureInfo.InvariantCulture); ++i; break;
        case "--metrics-out": metricsOut = value; ++i; break;
        case "--plan-out": planOut = value; ++i; break;
        default: throw new ArgumentException("unknown argument " + args[i]);
      }
    }
    using (var options = new Options()) {
      options.Seed = seed;
      if (samples > 0) options.SamplesPerPoint = samples;
      if (threads >= 0) options.Threads = threads;
      Console.WriteLine("laserseq {0} from C#: planning plateaus38, seed {1}", Library.Version, seed);
      using (var planner = Planner.Builtin("plateaus38", options)) {
        var watch = System.Diagnostics.Stopwatch.StartNew();
        using (var plan = planner.Plan()) {
          double seconds = watch.Elapsed.TotalSeconds;
          var m = plan.Metrics;
          var tasks = plan.Tasks;
          Console.WriteLine("planned {0} contours in {1:F2} s ({2} skipped), objective ({3}) {4:F4}", tasks.Length,
                            seconds, plan.Skipped.Length, plan.ObjectiveMetric, m["objective"]);
          Console.WriteLine();
          Console.WriteLine("plan metrics (reference paper, Table 2)");
          Console.WriteLine("  {0,-28} {1,10} {2,10} {3,8}", "", "total", "intertask", "share");
          Console.WriteLine("  {0,-28} {1,10:F3} {2,10:F3} {3,7:F1}%", "flange travel, m", m["flange_travel"],
                            m["intertask_flange_travel"],
                            m["flange_travel"] > 0 ? 100.0 * m["intertask_flange_travel"] / m["flange_travel"] : 0.0);
          Console.WriteLine("  {0,-28} {1,10:F3} {2,10:F3} {3,7:F1}%", "reconfiguration time, s",
                            m["reconfiguration_time"], m["intertask_time"], 100.0 * m["intertask_share"]);
          Console.WriteLine("  process time {0:F3} s, intertask time {1:F3} s, cycle time {2:F3} s", m["process_time"],
                            m["intertask_time"], m["cycle_time"]);
          string summary;
          int violations;
          bool passed = plan.Check(out summary, out violations);
          Console.WriteLine();
          Console.WriteLine("check: {0}", summary);
          if (metricsOut != null) {
            var text = new StringBuilder();
            foreach (var kv in plan.MetricList)
              text.AppendFormat(CultureInfo.InvariantCulture, "{0} {1:R}\n", kv.Key, kv.Value);
            text.Append("sequence");
            foreach (var t in tasks) text.Append(' ').Append(t.ContourId);
            text.Append('\n');
            File.WriteAllText(metricsOut, text.ToString());
          }
          if (planOut != null) plan.Write(planOut, Unit.Metre);
          return passed ? 0 : 1;
        }
      }
    }
  }
}

// The bindings' own checks: every failure a status with a message, progress, cancellation from another
// thread, and a plan of the sheet read in every way the bindings offer.
static class SelfTest {
  static int failures = 0;

  static void Check(bool ok, string what) {
    if (!ok) {
      Console.Error.WriteLine("self-test: FAILED: " + what);
      ++failures;
    }
  }

  static void Throws(Action action, Status status, string fragment, string what) {
    try {
      action();
      Check(false, what + ": no exception");
    } catch (LaserseqException e) {
      Check(e.Status == status, what + ": status " + e.Status + ", expected " + status + " (" + e.Message + ")");
      Check(e.Message.Contains(fragment), what + ": the message \"" + e.Message + "\" does not name \"" + fragment + "\"");
    }
  }

  public static int Run(string cellPath, string contoursPath) {
    Check(Library.Version.Split('.').Length == 3, "version " + Library.Version);
    using (var o = new Options()) {
      Throws(() => o.SamplesPerPoint = 0, Status.InvalidArgument, "samples", "0 samples");
      Throws(() => o.Threads = -1, Status.InvalidArgument, "threads", "-1 threads");
      Throws(() => o.Deadline = double.NaN, Status.InvalidArgument, "deadline", "a NaN deadline");
      Throws(() => o.Metric = (Metric)9, Status.InvalidArgument, "metric", "metric 9");
    }
    Throws(() => Planner.Builtin("nothing"), Status.InvalidArgument, "nothing", "an unknown workpiece");
    Throws(() => Planner.Builtin(null), Status.InvalidArgument, "workpiece is NULL", "a null workpiece");
    Throws(() => Planner.FromFiles("/nonexistent/cell.json", contoursPath), Status.BadInput, "/nonexistent/cell.json",
           "a missing cell file");
    Throws(() => Planner.FromJson("{}", "[1, 2"), Status.BadInput, "<contours>", "malformed contours JSON");

    // The sheet, from its files and from their texts: the same plan, which passes the checker.
    using (var options = new Options { Seed = 3, SamplesPerPoint = 12, Threads = 2 })
    using (var files = Planner.FromFiles(cellPath, contoursPath, options))
    using (var texts = Planner.FromJson(File.ReadAllText(cellPath), File.ReadAllText(contoursPath),
                                        Path.GetDirectoryName(cellPath), options)) {
      var steps = new HashSet<Step>();
      files.OnProgress = p => steps.Add(p.Step);
      using (var a = files.Plan())
      using (var b = texts.Plan()) {
        Check(steps.Count == 5, "progress reported " + steps.Count + " steps, not 5");
        var ids = files.ContourIds;
        var tasks = a.Tasks;
        Check(tasks.Length + a.Skipped.Length == ids.Length, "every contour planned or skipped");
        Check(a.Joints.Length == 9 && a.Joints[0] == "a1", "nine joints, a1 first");
        foreach (var t in tasks) {
          Check(ids[t.ContourIndex] == t.ContourId, "task " + t.ContourId + "'s index");
          Check(t.Joints.GetLength(0) == t.Times.Length && t.Joints.GetLength(1) == 9, "task " + t.ContourId + "'s rows");
        }
        var moves = a.Moves;
        Check(moves.Length == tasks.Length - 1, "a move between consecutive tasks");
        for (int i = 0; i < moves.Length; ++i) {
          int last = tasks[i].Times.Length - 1;
          for (int j = 0; j < 9; ++j) {
            Check(moves[i].Start[j] == tasks[i].Joints[last, j], "move " + i + " starts at its task's exit");
            Check(moves[i].End[j] == tasks[i + 1].Joints[0, j], "move " + i + " ends at the next task's entry");
          }
        }
        var ma = a.Metrics;
        var mb = b.Metrics;
        Check(ma["cycle_time"] == mb["cycle_time"] && ma["flange_travel"] == mb["flange_travel"],
              "the same plan from files and from texts");
        string summary;
        int violations;
        Check(a.Check(out summary, out violations) && violations == 0, "the checker passes the plan: " + summary);
        Check(a.ToJson(Unit.Metre).Contains("\"laserseq/plan\""), "the plan's JSON");
        Throws(() => a.Write("/nonexistent/folder/plan.json"), Status.IoError, "/nonexistent/folder", "an unwritable plan file");
      }
    }

    // Cancel plateaus38 from another thread once it is sampling configurations.
    using (var options = new Options { Threads = 2 })
    using (var planner = Planner.Builtin("plateaus38", options)) {
      var running = new ManualResetEventSlim(false);
      planner.OnProgress = p => { if (p.Step >= Step.Configurations) running.Set(); };
      DateTime cancelledAt = DateTime.MinValue;
      var canceller = new Thread(() => {
        running.Wait();
        cancelledAt = DateTime.UtcNow;
        planner.Cancel();
      });
      canceller.Start();
      Plan partial;
      string message;
      Status status = planner.TryPlan(out partial, out message);
      DateTime returnedAt = DateTime.UtcNow;
      canceller.Join();
      Check(status == Status.Cancelled, "cancelled: status " + status + " (" + message + ")");
      Check(message.Contains("cancelled"), "the cancellation's message: " + message);
      Check((returnedAt - cancelledAt).TotalSeconds < 2.0, "returned " + (returnedAt - cancelledAt).TotalSeconds + " s after Cancel");
      if (partial != null) {
        Check(!partial.Complete, "a partial plan after a cancellation");
        partial.Dispose();
      }
      planner.OnProgress = null;
    }
    Console.WriteLine(failures == 0 ? "self-test passed" : "self-test: " + failures + " failures");
    return failures == 0 ? 0 : 1;
  }
}
