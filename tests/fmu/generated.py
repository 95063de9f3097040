"""What the harness asks of real masters with an FMU generated for another rotor (scripts/build-fmu
ROTOR.toml), one function per scenario, each run in a subprocess of its own (conftest.py) with the
FMU in $FMU. Every function returns something JSON can carry."""

import os
import sys
import zipfile


def fmu_path():
    return os.environ["FMU"]


def contents():
    """The variables' names, the rotor_file parameter's start value and the files in resources/."""
    from fmpy import read_model_description

    description = read_model_description(fmu_path())
    start = next(v.start for v in description.modelVariables if v.name == "rotor_file")
    with zipfile.ZipFile(fmu_path()) as archive:
        resources = {name: archive.read(name).decode() for name in archive.namelist() if name.startswith("resources/")}
    return {"names": [v.name for v in description.modelVariables], "rotor_file": start, "resources": resources}


def validate():
    from fmpy.validation import validate_fmu

    return validate_fmu(fmu_path())


def fmpy_run(stop_time, step, start_values, outputs):
    """simulate_fmu at the inputs' start values with `start_values` set; the `outputs` at each step."""
    from fmpy import simulate_fmu

    result = simulate_fmu(
        fmu_path(), stop_time=stop_time, step_size=step, output_interval=step, start_values=start_values, output=outputs
    )
    return {name: result[name].tolist() for name in result.dtype.names}


def libcosim_run(stop_time, step, start_values, outputs):
    """The same run through libcosim (DNV's OSP): the Real `outputs` after each step."""
    from fmpy import read_model_description
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    types = {v.name: v.type for v in read_model_description(fmu_path()).modelVariables}
    execution = CosimExecution.from_step_size(step_size=int(round(step * 1e9)))
    index = execution.add_local_slave(local_slave=CosimLocalSlave(fmu_path=fmu_path(), instance_name="rotor"))
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
    for name, value in start_values.items():
        setter = {
            "Real": execution.real_initial_value,
            "Boolean": execution.boolean_initial_value,
            "String": execution.string_initial_value,
        }[types[name]]
        assert setter(index, refs[name], value), name
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    real_outputs = [name for name in outputs if types[name] == "Real"]
    rows = []
    for k in range(int(round(stop_time / step))):
        if not execution.step(1):
            return {"stepped": k, "rows": rows}
        values = observer.last_real_values(index, [refs[name] for name in real_outputs])
        rows.append(dict(zip(real_outputs, values), time=(k + 1) * step))
    return {"stepped": len(rows), "rows": rows}


def fmpy_refused(start_values):
    """simulate_fmu with `start_values` that the FMU refuses: whether it raised, and the log."""
    from fmpy import simulate_fmu

    messages = []

    def logger(*args):
        messages.append(" ".join(a.decode() if isinstance(a, bytes) else str(a) for a in args[1:]))

    try:
        simulate_fmu(fmu_path(), stop_time=0.01, output_interval=1e-3, start_values=start_values, logger=logger)
        raised = False
    except Exception:  # noqa: BLE001 - the type is fmpy's business; the message matters
        raised = True
    return {"raised": raised, "log": "\n".join(messages)}


if __name__ == "__main__":
    import json

    function = globals()[sys.argv[1]]
    arguments = json.loads(sys.argv[2]) if len(sys.argv) > 2 else []
    print("RESULT " + json.dumps(function(*arguments)))
