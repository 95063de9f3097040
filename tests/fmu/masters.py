"""What the harness asks of real FMI masters, one function per scenario.

Each function runs in a subprocess of its own (see conftest.py): a crash inside the FMU then fails one
test instead of killing pytest, and fmpy's process-wide logger (it keeps a single global callback)
cannot leak from one scenario into the next. Every function returns something JSON can carry.
"""

import math
import os
import sys

import numpy as np

RPM = 2.0 * math.pi / 60.0


def fmu_path():
    return os.environ["FMU"]


# ---------------------------------------------------------------------------------------------------
# fmpy


def validate():
    from fmpy.validation import validate_fmu

    return validate_fmu(fmu_path())


def run_up_input(stop_time):
    """An LPR run-up from 3000 to 7000 rpm over `stop_time`, as fmpy's input table."""
    return np.array([(0.0, 3000.0 * RPM), (stop_time, 7000.0 * RPM)], dtype=[("time", float), ("lpr_speed", float)])


OUTPUTS = ["D4_x", "D4_y", "D4_theta_z", "rub_normal_force", "rub_radial_displacement", "rub_state", "lpr_angle", "hpr_angle"]


def fmpy_run_up(stop_time, step, reduced_order_model=False):
    from fmpy import simulate_fmu

    result = simulate_fmu(
        fmu_path(),
        stop_time=stop_time,
        step_size=step,
        output_interval=step,
        input=run_up_input(stop_time),
        output=OUTPUTS + ["lpr_speed"],
        start_values={"reduced_order_model": True} if reduced_order_model else {},
    )
    return {name: result[name].tolist() for name in result.dtype.names}


def fmpy_record_run_up(stop_time, step, time_step, to_rpm, clearance, csv_path):
    """An LPR run-up from 3000 rpm to `to_rpm` over `stop_time`, every output recorded at every
    communication point and written by fmpy's write_csv (what scripts/fmu_run_up.py does); returns the
    number of rows."""
    from fmpy import simulate_fmu
    from fmpy.util import write_csv

    ramp = np.array([(0.0, 3000.0 * RPM), (stop_time, to_rpm * RPM)], dtype=[("time", float), ("lpr_speed", float)])
    result = simulate_fmu(
        fmu_path(),
        stop_time=stop_time,
        step_size=step,
        output_interval=step,
        input=ramp,
        start_values={"time_step": time_step, "clearance": clearance},
    )
    write_csv(csv_path, result)
    return len(result)


def fmpy_run_up_with_derivatives(stop_time, step):
    """The run-up of fmpy_run_up through fmpy's FMU2Slave, with the ramp's value and its slope
    (fmi2SetRealInputDerivatives, which canInterpolateInputs allows) at every communication point.
    (simulate_fmu's set_input_derivatives cannot be used: fmpy 0.3.x sizes its derivative buffer for
    nine inputs and fails on one.)"""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    description = read_model_description(fmu_path())
    vr = {v.name: v.valueReference for v in description.modelVariables}
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=extract(fmu_path()), modelIdentifier="rubsim",
                    instanceName="ramp")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    start, slope = 3000.0 * RPM, (7000.0 - 3000.0) * RPM / stop_time
    fmu.setReal([vr["lpr_speed"]], [start])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    outputs = [vr[name] for name in ["lpr_angle", "hpr_angle", "D4_x", "D4_y", "rub_normal_force"]]
    steps = round(stop_time / step)
    rows = {"time": [0.0], "lpr_angle": [0.0], "hpr_angle": [0.0], "D4_x": [], "D4_y": [], "rub_normal_force": []}
    for k in range(steps):
        t = k * step
        fmu.setReal([vr["lpr_speed"]], [start + slope * t])
        fmu.setRealInputDerivatives([vr["lpr_speed"]], [1], [slope])
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        values = fmu.getReal(outputs)
        rows["time"].append((k + 1) * step)
        for name, value in zip(["lpr_angle", "hpr_angle", "D4_x", "D4_y", "rub_normal_force"], values):
            rows[name].append(value)
    fmu.terminate()
    fmu.freeInstance()
    return rows


def fmpy_log_of_bad_calls():
    """Illegal call sequence, NaN input, h <= 0 and an out-of-range parameter through FMU2Slave. fmpy's
    default logger prints what the FMU logs on stdout, where the test reads it."""
    from fmpy import extract, read_model_description
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import FMU2Slave

    description = read_model_description(fmu_path())
    directory = extract(fmu_path())
    vr = {v.name: v.valueReference for v in description.modelVariables}
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=directory, modelIdentifier="rubsim", instanceName="bad")
    fmu.instantiate()
    outcomes = {}

    def initialized():
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()

    def attempt(name, call, setup=lambda: None):
        """`call` from a fresh instance (after `setup`); an fmi2Error leaves the instance in the Error
        state, where stepping is an illegal call sequence until fmi2Reset."""
        fmu.reset()
        setup()
        try:
            call()
            outcomes[name] = "ok"
        except FMICallException as e:
            outcomes[name] = e.status
            try:
                fmu.doStep(0.0, 1e-3)
                outcomes[name + ": then"] = "stepped"
            except FMICallException as again:
                outcomes[name + ": then"] = again.status

    attempt("doStep before init", lambda: fmu.doStep(0.0, 1e-3))
    attempt("NaN input", lambda: fmu.setReal([vr["lpr_speed"]], [float("nan")]))
    attempt("friction out of range", lambda: fmu.setReal([vr["friction_coefficient"]], [5.0]))
    attempt("h = 0", lambda: fmu.doStep(0.0, 0.0), initialized)
    attempt("h < 0", lambda: fmu.doStep(0.0, -1e-3), initialized)
    attempt("wrong communication point", lambda: fmu.doStep(0.3, 1e-3), initialized)
    attempt("good step", lambda: fmu.doStep(0.0, 1e-3), initialized)
    fmu.terminate()
    fmu.freeInstance()
    sys.stdout.flush()
    return outcomes


def fmpy_messages(stop_time):
    """simulate_fmu with a logger: what the FMU logs for a bad call sequence (printed by fmpy)."""
    from fmpy import simulate_fmu

    messages = []

    def logger(*args):
        messages.append([a.decode() if isinstance(a, bytes) else str(a) for a in args[1:]])

    result = {}
    try:
        simulate_fmu(fmu_path(), stop_time=stop_time, output_interval=1e-3, start_values={"time_step": -1.0}, logger=logger)
        result["raised"] = False
    except Exception as e:  # noqa: BLE001 - the type is fmpy's business; the message matters
        result["raised"] = True
        result["exception"] = str(e)
    result["messages"] = messages
    return result


def state_replay(save_at, stop):
    """Save at `save_at`, run to `stop`, restore, replay; serialize, deserialize into a new instance,
    replay there. Returns the three output histories."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    description = read_model_description(fmu_path())
    directory = extract(fmu_path())
    vr = {v.name: v.valueReference for v in description.modelVariables}
    refs = [vr[name] for name in OUTPUTS if description.modelVariables[[v.name for v in description.modelVariables].index(name)].type == "Real"]
    h = 5e-4

    def new():
        fmu = FMU2Slave(guid=description.guid, unzipDirectory=directory, modelIdentifier="rubsim", instanceName="replay")
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        return fmu

    def advance(fmu, t0, t1):
        rows = []
        n = int(round((t1 - t0) / h))
        for k in range(n):
            t = t0 + k * h
            fmu.setReal([vr["lpr_speed"]], [(5000.0 + 8000.0 * t) * RPM])
            fmu.doStep(t, h)
            rows.append(fmu.getReal(refs))
        return rows

    fmu = new()
    advance(fmu, 0.0, save_at)
    state = fmu.getFMUstate()
    first = advance(fmu, save_at, stop)
    fmu.setFMUstate(state)
    second = advance(fmu, save_at, stop)
    serialized = bytes(fmu.serializeFMUstate(state))
    fmu.freeFMUstate(state)
    other = new()
    restored = other.deSerializeFMUstate(serialized)
    other.setFMUstate(restored)
    third = advance(other, save_at, stop)
    for f in (fmu, other):
        f.terminate()
        f.freeInstance()
    return {"first": first, "second": second, "third": third, "bytes": len(serialized)}


def reset_restores_defaults():
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    description = read_model_description(fmu_path())
    directory = extract(fmu_path())
    vr = {v.name: v.valueReference for v in description.modelVariables}
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=directory, modelIdentifier="rubsim")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.setReal([vr["friction_coefficient"], vr["lpr_speed"]], [0.3, 400.0])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    for k in range(10):
        fmu.doStep(k * 1e-3, 1e-3)
    before = fmu.getReal([vr["friction_coefficient"], vr["lpr_speed"], vr["lpr_angle"]])
    fmu.reset()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    after = fmu.getReal([vr["friction_coefficient"], vr["lpr_speed"], vr["lpr_angle"]])
    fmu.terminate()
    fmu.freeInstance()
    return {"before": before, "after": after}


def wrong_guid():
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    description = read_model_description(fmu_path())
    directory = extract(fmu_path())
    fmu = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=directory, modelIdentifier="rubsim")
    try:
        fmu.instantiate()
        return "instantiated"
    except Exception as e:  # noqa: BLE001
        return type(e).__name__ + ": " + str(e)


def load_unload(cycles):
    """`cycles` full simulate_fmu runs in one process (fmpy loads and dlcloses the library every time);
    afterwards no copy of the FMU's library may stay mapped and no thread may be left over."""
    import threading

    from fmpy import simulate_fmu

    baseline = len(os.listdir("/proc/self/task"))  # numpy's BLAS may run threads of its own
    for _ in range(cycles):
        simulate_fmu(fmu_path(), stop_time=2e-3, output_interval=1e-3)
    with open("/proc/self/maps") as maps:
        mapped = [line for line in maps if "rubsim.so" in line]
    threads = len(os.listdir("/proc/self/task"))
    return {"mapped": mapped, "threads": threads, "baseline_threads": baseline, "python_threads": threading.active_count()}


def two_instances(threaded):
    """Two instances at different speeds, stepped in turn or in two threads; each equals a lone run."""
    import threading

    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    description = read_model_description(fmu_path())
    directory = extract(fmu_path())
    vr = {v.name: v.valueReference for v in description.modelVariables}
    refs = [vr["D4_x"], vr["rub_normal_force"]]

    def make(name, speed):
        fmu = FMU2Slave(guid=description.guid, unzipDirectory=directory, modelIdentifier="rubsim", instanceName=name)
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.setReal([vr["lpr_speed"]], [speed])
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        return fmu

    def run(fmu, out):
        for k in range(60):
            fmu.doStep(k * 1e-3, 1e-3)
            out.append(fmu.getReal(refs))

    speeds = [5000.0 * RPM, 5800.0 * RPM]
    lone = []
    for speed in speeds:
        fmu, out = make("lone", speed), []
        run(fmu, out)
        fmu.terminate()
        fmu.freeInstance()
        lone.append(out)
    pair = [make("a", speeds[0]), make("b", speeds[1])]
    outs = [[], []]
    if threaded:
        workers = [threading.Thread(target=run, args=(f, o)) for f, o in zip(pair, outs)]
        for w in workers:
            w.start()
        for w in workers:
            w.join()
    else:
        for k in range(60):
            for f, o in zip(pair, outs):
                f.doStep(k * 1e-3, 1e-3)
                o.append(f.getReal(refs))
    for f in pair:
        f.terminate()
        f.freeInstance()
    return {"lone": lone, "pair": outs}


# ---------------------------------------------------------------------------------------------------
# libcosimpy


def libcosim_run_up(stop_time, step):
    """The fmpy run-up through libcosim (DNV's OSP): the same zero-order-hold input at each step."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    step_ns = int(round(step * 1e9))
    execution = CosimExecution.from_step_size(step_size=step_ns)
    index = execution.add_local_slave(local_slave=CosimLocalSlave(fmu_path=fmu_path(), instance_name="rotor"))
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    manipulator = CosimManipulator.create_override()
    execution.add_manipulator(manipulator=manipulator)
    table = run_up_input(stop_time)
    (t0, w0), (t1, w1) = table[0], table[1]
    real_outputs = [name for name in OUTPUTS if name != "rub_state"]
    rows = []
    steps = int(round(stop_time / step))
    # fmpy records the outputs at t0 first; libcosim initializes at the first step.
    for k in range(steps):
        t = k * step
        speed = w0 + (w1 - w0) * (t - t0) / (t1 - t0)
        manipulator.slave_real_values(index, [refs["lpr_speed"]], [speed])
        execution.step(1)
        values = observer.last_real_values(index, [refs[name] for name in real_outputs])
        rows.append(dict(zip(real_outputs, values), time=(k + 1) * step))
    return rows


if __name__ == "__main__":
    import json

    function = globals()[sys.argv[1]]
    arguments = json.loads(sys.argv[2]) if len(sys.argv) > 2 else []
    print("RESULT " + json.dumps(function(*arguments)))
