// C# bindings of the laserseq C API (include/laserseq/c_api.h) by P/Invoke: liblaserseq_c.so must be on the
// loader's path (LD_LIBRARY_PATH, or an installed library). Handles are IDisposable; every failing call
// throws a LaserseqException carrying the C API's status and message. Plain .NET Framework 4 / Mono:
// compile with `mcs Laserseq.cs YourProgram.cs`.
//
//   using (var options = new Laserseq.Options { Seed = 1 })
//   using (var planner = Laserseq.Planner.Builtin("plateaus38", options))
//   using (var plan = planner.Plan())
//     Console.WriteLine(plan.Metrics["cycle_time"]);
//
// Thread safety is the C API's: a Planner runs one Plan at a time, Cancel may be called from any thread,
// a Plan may be read from any number of threads.

using System;
using System.Collections.Generic;
using System.Runtime.InteropServices;
using System.Text;

namespace Laserseq {

/// <summary>What a call did (ls_status).</summary>
public enum Status {
  Ok = 0, InvalidArgument = 1, BadInput = 2, IoError = 3, Busy = 4, Unreachable = 5, Infeasible = 6,
  Cancelled = 7, Deadline = 8, OutOfMemory = 9, InternalError = 10
}

/// <summary>The steps of the pipeline (ls_step).</summary>
public enum Step { EntryPoints = 0, Configurations = 1, Connectivity = 2, Solve = 3, Decode = 4 }

/// <summary>What the E-GTSP minimises (ls_metric, the tool's --metric).</summary>
public enum Metric { Auto = 0, PerJointTime = 1, Synchronised = 2 }

/// <summary>Step 4's search (ls_sequencer).</summary>
public enum Sequencer { Contours = 0, Memetic = 1 }

/// <summary>Length unit of a written plan file (ls_unit).</summary>
public enum Unit { Millimetre = 0, Metre = 1 }

/// <summary>A failed call: the C API's status and its message.</summary>
public sealed class LaserseqException : Exception {
  public Status Status { get; private set; }
  public LaserseqException(Status status, string message) : base(message) { Status = status; }
}

/// <summary>A progress report (see ls_progress_fn).</summary>
public struct Progress {
  public Step Step;
  public ulong Done;
  public ulong Total;
  public string Detail;
}

internal static class Native {
  const string Lib = "laserseq_c";
  const CallingConvention Cdecl = CallingConvention.Cdecl;

  [StructLayout(LayoutKind.Sequential)]
  internal struct TaskInfo {
    public IntPtr contour_id;
    public UIntPtr contour_index;
    public int reverse;
    public double entry_sigma;
    public UIntPtr sample_count;
    public double duration;
  }

  [StructLayout(LayoutKind.Sequential)]
  internal struct MoveInfo {
    public UIntPtr from_task;
    public UIntPtr to_task;
    public IntPtr from_contour;
    public IntPtr to_contour;
    public double time;
    public IntPtr start;
    public IntPtr end;
    public UIntPtr sample_count;
  }

  [StructLayout(LayoutKind.Sequential)]
  internal struct Metrics {
    public double process_time, intertask_time, reconfiguration_time, intertask_share, flange_travel,
        intertask_flange_travel, cycle_time, objective;
    public IntPtr objective_metric;
  }

  [UnmanagedFunctionPointer(CallingConvention.Cdecl)]
  internal delegate void ProgressFn(IntPtr user, Step step, UIntPtr done, UIntPtr total, IntPtr detail);

  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern IntPtr ls_version_string();
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern IntPtr ls_error_message(IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_error_status(IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern void ls_error_free(IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern void ls_string_free(IntPtr s);

  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_create(out IntPtr o, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern void ls_options_free(IntPtr o);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_seed(IntPtr o, ulong v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_threads(IntPtr o, long v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_samples_per_point(IntPtr o, long v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_max_draws(IntPtr o, long v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_entry_candidates(IntPtr o, long v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_deadline(IntPtr o, double v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_time_limit(IntPtr o, double v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_stall(IntPtr o, long v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_sequencer(IntPtr o, Sequencer v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_search_stall(IntPtr o, long v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_kicks(IntPtr o, long v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_chains(IntPtr o, long v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_refine(IntPtr o, long v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_runs(IntPtr o, long v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_pool_runs(IntPtr o, int v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_entry_joint(IntPtr o, int v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_entry_shared(IntPtr o, int v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_entry_choice(IntPtr o, long rounds, long alternatives, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_iterations(IntPtr o, long v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_population(IntPtr o, long v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_verify_rounds(IntPtr o, long v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_resolution(IntPtr o, double v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_interpolation_tolerance(IntPtr o, double v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_skip_unreachable(IntPtr o, int v, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_options_set_metric(IntPtr o, Metric v, out IntPtr e);

  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_planner_create_builtin(byte[] name, IntPtr o, out IntPtr p, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_planner_create_from_files(byte[] cell, byte[] contours, IntPtr o, out IntPtr p, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_planner_create_from_json(byte[] cell, byte[] contours, byte[] meshes, IntPtr o, out IntPtr p, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern void ls_planner_free(IntPtr p);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_planner_contour_count(IntPtr p, out UIntPtr n, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_planner_contour_id(IntPtr p, UIntPtr i, out IntPtr id, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_planner_warning_count(IntPtr p, out UIntPtr n, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_planner_warning(IntPtr p, UIntPtr i, out IntPtr text, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_planner_set_progress(IntPtr p, ProgressFn fn, IntPtr user, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_planner_plan(IntPtr p, out IntPtr plan, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_planner_cancel(IntPtr p, out IntPtr e);

  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern void ls_plan_free(IntPtr plan);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_complete(IntPtr plan, out int c, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_joint_count(IntPtr plan, out UIntPtr n, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_joint_name(IntPtr plan, UIntPtr i, out IntPtr name, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_task_count(IntPtr plan, out UIntPtr n, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_task(IntPtr plan, UIntPtr i, out TaskInfo t, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_task_trajectory(IntPtr plan, UIntPtr i, out IntPtr times, out IntPtr q, out UIntPtr rows, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_move_count(IntPtr plan, out UIntPtr n, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_move(IntPtr plan, UIntPtr i, out MoveInfo m, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_move_path(IntPtr plan, UIntPtr i, out IntPtr times, out IntPtr q, out UIntPtr rows, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_skipped_count(IntPtr plan, out UIntPtr n, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_skipped(IntPtr plan, UIntPtr i, out IntPtr id, out UIntPtr index, out IntPtr reason, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_metrics(IntPtr plan, out Metrics m, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_metric_count(IntPtr plan, out UIntPtr n, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_metric(IntPtr plan, UIntPtr i, out IntPtr name, out double value, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_write(IntPtr plan, byte[] path, Unit unit, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_to_json(IntPtr plan, Unit unit, out IntPtr text, out IntPtr e);
  [DllImport(Lib, CallingConvention = Cdecl)]
  internal static extern Status ls_plan_check(IntPtr plan, out int passed, out UIntPtr violations, out IntPtr summary, out IntPtr e);

  // A NUL-terminated UTF-8 copy of a string (null stays null: the C API's NULL).
  internal static byte[] Utf8(string s) {
    if (s == null) return null;
    byte[] bytes = Encoding.UTF8.GetBytes(s);
    byte[] text = new byte[bytes.Length + 1];
    Array.Copy(bytes, text, bytes.Length);
    return text;
  }

  // A NUL-terminated UTF-8 string the library owns, as a C# string.
  internal static string Text(IntPtr p) {
    if (p == IntPtr.Zero) return null;
    int n = 0;
    while (Marshal.ReadByte(p, n) != 0) ++n;
    byte[] bytes = new byte[n];
    Marshal.Copy(p, bytes, 0, n);
    return Encoding.UTF8.GetString(bytes);
  }

  // Throws for a failed call, with the error's message; frees the error either way.
  internal static void Check(Status status, IntPtr error) {
    string message = Text(ls_error_message(error));
    ls_error_free(error);
    if (status != Status.Ok) throw new LaserseqException(status, message);
  }

  internal static double[,] Rows(IntPtr data, int rows, int columns) {
    var flat = new double[rows * columns];
    if (rows > 0) Marshal.Copy(data, flat, 0, flat.Length);
    var table = new double[rows, columns];
    Buffer.BlockCopy(flat, 0, table, 0, flat.Length * sizeof(double));
    return table;
  }

  internal static double[] Values(IntPtr data, int n) {
    var values = new double[n];
    if (n > 0) Marshal.Copy(data, values, 0, n);
    return values;
  }
}

/// <summary>The library's version ("0.1.0").</summary>
public static class Library {
  public static string Version { get { return Native.Text(Native.ls_version_string()); } }
}

/// <summary>Planning options (ls_options); the defaults are `laserseq plan`'s. A setter throws for a value
/// out of range.</summary>
public sealed class Options : IDisposable {
  internal IntPtr Handle;
  public Options() {
    IntPtr e;
    Native.Check(Native.ls_options_create(out Handle, out e), e);
  }
  delegate Status Setter<T>(IntPtr o, T v, out IntPtr e);
  void Set<T>(Setter<T> set, T value) {
    if (Handle == IntPtr.Zero) throw new ObjectDisposedException("Options");
    IntPtr e;
    Native.Check(set(Handle, value, out e), e);
  }
  public ulong Seed { set { Set<ulong>(Native.ls_options_set_seed, value); } }
  public long Threads { set { Set<long>(Native.ls_options_set_threads, value); } }
  public long SamplesPerPoint { set { Set<long>(Native.ls_options_set_samples_per_point, value); } }
  public long MaxDraws { set { Set<long>(Native.ls_options_set_max_draws, value); } }
  public long EntryCandidates { set { Set<long>(Native.ls_options_set_entry_candidates, value); } }
  /// <summary>Seconds from the start of Planner.Plan; double.PositiveInfinity for none.</summary>
  public double Deadline { set { Set<double>(Native.ls_options_set_deadline, value); } }
  public double TimeLimit { set { Set<double>(Native.ls_options_set_time_limit, value); } }
  public Sequencer Sequencer { set { Set<Sequencer>(Native.ls_options_set_sequencer, value); } }
  public long SearchStall { set { Set<long>(Native.ls_options_set_search_stall, value); } }
  public long Kicks { set { Set<long>(Native.ls_options_set_kicks, value); } }
  public long Chains { set { Set<long>(Native.ls_options_set_chains, value); } }
  public long Refine { set { Set<long>(Native.ls_options_set_refine, value); } }
  /// <summary>Independent runs of the whole pipeline, each with its own seed; the best plan kept (--runs).</summary>
  public long Runs { set { Set<long>(Native.ls_options_set_runs, value); } }
  /// <summary>With Runs above 1: the runs pooled, the pooled plan kept where better (--pool).</summary>
  public bool PoolRuns { set { Set<int>(Native.ls_options_set_pool_runs, value ? 1 : 0); } }
  /// <summary>Step 4b: true, every contour's entry points in one E-GTSP the search chooses from; false, per contour
  /// the cheapest between its neighbours in the tour (--entry-mode joint|greedy).</summary>
  public bool EntryJoint { set { Set<int>(Native.ls_options_set_entry_joint, value ? 1 : 0); } }
  /// <summary>Step 4b, joint, 2 or more alternatives: true, a contour's alternatives connected together (cut at its
  /// points into pieces, each built once); false (the default), a ladder from each (--entry-ladders shared|own).</summary>
  public bool EntryShared { set { Set<int>(Native.ls_options_set_entry_shared, value ? 1 : 0); } }
  /// <summary>Step 4b: rounds of choosing closed contours' entry points again, and the other points tried per
  /// contour and round (--entry-rounds, --entry-alternatives).</summary>
  public void EntryChoice(long rounds, long alternatives) {
    if (Handle == IntPtr.Zero) throw new ObjectDisposedException("Options");
    IntPtr e;
    Native.Check(Native.ls_options_set_entry_choice(Handle, rounds, alternatives, out e), e);
  }
  public long Stall { set { Set<long>(Native.ls_options_set_stall, value); } }
  public long Iterations { set { Set<long>(Native.ls_options_set_iterations, value); } }
  public long Population { set { Set<long>(Native.ls_options_set_population, value); } }
  public long VerifyRounds { set { Set<long>(Native.ls_options_set_verify_rounds, value); } }
  public double Resolution { set { Set<double>(Native.ls_options_set_resolution, value); } }
  public double InterpolationTolerance { set { Set<double>(Native.ls_options_set_interpolation_tolerance, value); } }
  public bool SkipUnreachable { set { Set<int>(Native.ls_options_set_skip_unreachable, value ? 1 : 0); } }
  public Metric Metric { set { Set<Metric>(Native.ls_options_set_metric, value); } }
  public void Dispose() {
    Native.ls_options_free(Handle);
    Handle = IntPtr.Zero;
  }
}

/// <summary>A cell and its contours, ready to plan (ls_planner).</summary>
public sealed class Planner : IDisposable {
  IntPtr handle;
#pragma warning disable 414  // only held: the library keeps a pointer to it, the collector must not free it
  Native.ProgressFn callback;
#pragma warning restore 414
  Action<Progress> progress;

  Planner(IntPtr h) { handle = h; }
  static IntPtr OptionsHandle(Options o) { return o == null ? IntPtr.Zero : o.Handle; }

  /// <summary>A built-in workpiece: "plateaus38" (as `laserseq plan` plans it by default), "sheet", "walls", "pipe".</summary>
  public static Planner Builtin(string workpiece, Options options = null) {
    IntPtr p, e;
    Native.Check(Native.ls_planner_create_builtin(Native.Utf8(workpiece), OptionsHandle(options), out p, out e), e);
    return new Planner(p);
  }
  public static Planner FromFiles(string cellPath, string contoursPath, Options options = null) {
    IntPtr p, e;
    Native.Check(Native.ls_planner_create_from_files(Native.Utf8(cellPath), Native.Utf8(contoursPath),
                                                     OptionsHandle(options), out p, out e), e);
    return new Planner(p);
  }
  public static Planner FromJson(string cellJson, string contoursJson, string meshFolder = null, Options options = null) {
    IntPtr p, e;
    Native.Check(Native.ls_planner_create_from_json(Native.Utf8(cellJson), Native.Utf8(contoursJson),
                                                    Native.Utf8(meshFolder), OptionsHandle(options), out p, out e), e);
    return new Planner(p);
  }

  public string[] ContourIds {
    get {
      UIntPtr n;
      IntPtr e;
      Native.Check(Native.ls_planner_contour_count(handle, out n, out e), e);
      var ids = new string[(int)n];
      for (int i = 0; i < ids.Length; ++i) {
        IntPtr id;
        Native.Check(Native.ls_planner_contour_id(handle, (UIntPtr)i, out id, out e), e);
        ids[i] = Native.Text(id);
      }
      return ids;
    }
  }

  public string[] Warnings {
    get {
      UIntPtr n;
      IntPtr e;
      Native.Check(Native.ls_planner_warning_count(handle, out n, out e), e);
      var warnings = new string[(int)n];
      for (int i = 0; i < warnings.Length; ++i) {
        IntPtr text;
        Native.Check(Native.ls_planner_warning(handle, (UIntPtr)i, out text, out e), e);
        warnings[i] = Native.Text(text);
      }
      return warnings;
    }
  }

  /// <summary>Called on the planning thread during Plan (null: none). Must not throw.</summary>
  public Action<Progress> OnProgress {
    set {
      progress = value;
      Native.ProgressFn fn = null;
      if (value != null) {
        fn = (user, step, done, total, detail) => progress(new Progress {
          Step = step, Done = (ulong)done, Total = (ulong)total, Detail = Native.Text(detail) });
      }
      IntPtr e;
      Native.Check(Native.ls_planner_set_progress(handle, fn, IntPtr.Zero, out e), e);
      callback = fn;
    }
  }

  /// <summary>Runs the pipeline. Returns the status; `plan` is the plan for Ok, the best one so far (or null)
  /// for Cancelled and Deadline, null otherwise; `message` says why when not Ok.</summary>
  public Status TryPlan(out Plan plan, out string message) {
    IntPtr p, e;
    Status status = Native.ls_planner_plan(handle, out p, out e);
    message = Native.Text(Native.ls_error_message(e));
    Native.ls_error_free(e);
    plan = p == IntPtr.Zero ? null : new Plan(p);
    return status;
  }

  /// <summary>Runs the pipeline; throws a LaserseqException unless it planned every contour.</summary>
  public Plan Plan() {
    Plan plan;
    string message;
    Status status = TryPlan(out plan, out message);
    if (status != Status.Ok) {
      if (plan != null) plan.Dispose();
      throw new LaserseqException(status, message);
    }
    return plan;
  }

  /// <summary>Stops the run in progress (from any thread).</summary>
  public void Cancel() {
    IntPtr e;
    Native.Check(Native.ls_planner_cancel(handle, out e), e);
  }

  public void Dispose() {
    Native.ls_planner_free(handle);
    handle = IntPtr.Zero;
  }
}

/// <summary>One contour processed.</summary>
public sealed class PlanTask {
  public string ContourId;
  public int ContourIndex;
  public bool Reverse;
  public double EntrySigma;
  public double Duration;
  public double[] Times;      // per sample, s
  public double[,] Joints;    // samples × joints, rad and m
}

/// <summary>One intertask move.</summary>
public sealed class Move {
  public int FromTask, ToTask;
  public string FromContour, ToContour;
  public double Time;
  public double[] Start, End;  // the configurations it joins
  public double[] PathTimes;
  public double[,] Path;       // samples × joints
}

/// <summary>A contour the plan leaves out.</summary>
public struct SkippedContour {
  public string ContourId;
  public int ContourIndex;
  public string Reason;
}

/// <summary>A plan (ls_plan): read into C# objects on demand.</summary>
public sealed class Plan : IDisposable {
  IntPtr handle;
  internal Plan(IntPtr h) { handle = h; }

  public bool Complete {
    get {
      int c;
      IntPtr e;
      Native.Check(Native.ls_plan_complete(handle, out c, out e), e);
      return c != 0;
    }
  }

  public string[] Joints {
    get {
      UIntPtr n;
      IntPtr e;
      Native.Check(Native.ls_plan_joint_count(handle, out n, out e), e);
      var names = new string[(int)n];
      for (int i = 0; i < names.Length; ++i) {
        IntPtr name;
        Native.Check(Native.ls_plan_joint_name(handle, (UIntPtr)i, out name, out e), e);
        names[i] = Native.Text(name);
      }
      return names;
    }
  }

  public PlanTask[] Tasks {
    get {
      int joints = Joints.Length;
      UIntPtr n;
      IntPtr e;
      Native.Check(Native.ls_plan_task_count(handle, out n, out e), e);
      var tasks = new PlanTask[(int)n];
      for (int i = 0; i < tasks.Length; ++i) {
        Native.TaskInfo t;
        Native.Check(Native.ls_plan_task(handle, (UIntPtr)i, out t, out e), e);
        IntPtr times, q;
        UIntPtr rows;
        Native.Check(Native.ls_plan_task_trajectory(handle, (UIntPtr)i, out times, out q, out rows, out e), e);
        tasks[i] = new PlanTask {
          ContourId = Native.Text(t.contour_id), ContourIndex = (int)t.contour_index, Reverse = t.reverse != 0,
          EntrySigma = t.entry_sigma, Duration = t.duration, Times = Native.Values(times, (int)rows),
          Joints = Native.Rows(q, (int)rows, joints) };
      }
      return tasks;
    }
  }

  public Move[] Moves {
    get {
      int joints = Joints.Length;
      UIntPtr n;
      IntPtr e;
      Native.Check(Native.ls_plan_move_count(handle, out n, out e), e);
      var moves = new Move[(int)n];
      for (int i = 0; i < moves.Length; ++i) {
        Native.MoveInfo m;
        Native.Check(Native.ls_plan_move(handle, (UIntPtr)i, out m, out e), e);
        IntPtr times, q;
        UIntPtr rows;
        Native.Check(Native.ls_plan_move_path(handle, (UIntPtr)i, out times, out q, out rows, out e), e);
        moves[i] = new Move {
          FromTask = (int)m.from_task, ToTask = (int)m.to_task, FromContour = Native.Text(m.from_contour),
          ToContour = Native.Text(m.to_contour), Time = m.time, Start = Native.Values(m.start, joints),
          End = Native.Values(m.end, joints), PathTimes = Native.Values(times, (int)rows),
          Path = Native.Rows(q, (int)rows, joints) };
      }
      return moves;
    }
  }

  public SkippedContour[] Skipped {
    get {
      UIntPtr n;
      IntPtr e;
      Native.Check(Native.ls_plan_skipped_count(handle, out n, out e), e);
      var skipped = new SkippedContour[(int)n];
      for (int i = 0; i < skipped.Length; ++i) {
        IntPtr id, reason;
        UIntPtr index;
        Native.Check(Native.ls_plan_skipped(handle, (UIntPtr)i, out id, out index, out reason, out e), e);
        skipped[i] = new SkippedContour { ContourId = Native.Text(id), ContourIndex = (int)index, Reason = Native.Text(reason) };
      }
      return skipped;
    }
  }

  /// <summary>The metrics under the plan file's names ("cycle_time", ...), SI units, in the file's order.</summary>
  public List<KeyValuePair<string, double>> MetricList {
    get {
      UIntPtr n;
      IntPtr e;
      Native.Check(Native.ls_plan_metric_count(handle, out n, out e), e);
      var list = new List<KeyValuePair<string, double>>();
      for (int i = 0; i < (int)n; ++i) {
        IntPtr name;
        double value;
        Native.Check(Native.ls_plan_metric(handle, (UIntPtr)i, out name, out value, out e), e);
        list.Add(new KeyValuePair<string, double>(Native.Text(name), value));
      }
      return list;
    }
  }

  /// <summary>The metrics by name.</summary>
  public Dictionary<string, double> Metrics {
    get {
      var map = new Dictionary<string, double>();
      foreach (var kv in MetricList) map[kv.Key] = kv.Value;
      return map;
    }
  }

  /// <summary>The name of the metric the tour minimised.</summary>
  public string ObjectiveMetric {
    get {
      Native.Metrics m;
      IntPtr e;
      Native.Check(Native.ls_plan_metrics(handle, out m, out e), e);
      return Native.Text(m.objective_metric);
    }
  }

  public void Write(string path, Unit unit = Unit.Millimetre) {
    IntPtr e;
    Native.Check(Native.ls_plan_write(handle, Native.Utf8(path), unit, out e), e);
  }

  public string ToJson(Unit unit = Unit.Millimetre) {
    IntPtr text, e;
    Native.Check(Native.ls_plan_to_json(handle, unit, out text, out e), e);
    string json = Native.Text(text);
    Native.ls_string_free(text);
    return json;
  }

  /// <summary>The independent plan checker: true when the plan passes; `summary` is its verdict.</summary>
  public bool Check(out string summary, out int violations) {
    int passed;
    UIntPtr count;
    IntPtr text, e;
    Native.Check(Native.ls_plan_check(handle, out passed, out count, out text, out e), e);
    summary = Native.Text(text);
    Native.ls_string_free(text);
    violations = (int)count;
    return passed != 0;
  }

  public void Dispose() {
    Native.ls_plan_free(handle);
    handle = IntPtr.Zero;
  }
}

}  // namespace Laserseq
