"""What careless masters and users do to the FMU, one function per scenario, each run in a subprocess
of its own with a timeout (conftest.py): a rotor file in the working directory, doctored saved
states, an endless communication step, a rotor file that never ends, a simulation that cannot go
on. Each returns the statuses the FMU answered and the messages it logged."""

import math
import os
import struct
import sys

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

RPM = 2.0 * math.pi / 60.0


class Slave:
    """An fmpy FMU2Slave with a logger that keeps every message, and value references by name."""

    def __init__(self, name="adversary"):
        from fmpy import calloc, free
        from fmpy.fmi2 import (
            fmi2CallbackAllocateMemoryTYPE,
            fmi2CallbackFreeMemoryTYPE,
            fmi2CallbackFunctions,
            fmi2CallbackLoggerTYPE,
        )
        from fmpy.logging import addLoggerProxy
        from ctypes import byref

        path = os.environ["FMU"]
        self.description = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in self.description.modelVariables}
        self.messages = []

        def logger(environment, instance, status, category, message):
            self.messages.append(message.decode())

        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(self.callbacks))
        self.fmu = FMU2Slave(guid=self.description.guid, unzipDirectory=extract(path), modelIdentifier="rubsim", instanceName=name)
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=True)

    def status(self, call):
        """0 when `call` succeeds, else the fmi2Status it failed with."""
        try:
            call()
            return 0
        except FMICallException as e:
            return e.status

    def real(self, name, value):
        self.fmu.setReal([self.vr[name]], [value])

    def get(self, name):
        return self.fmu.getReal([self.vr[name]])[0]

    def initialize(self):
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        return self.status(self.fmu.exitInitializationMode)

    def log(self):
        return "\n".join(self.messages)


def rotor_file_in_the_working_directory():
    """Runs in a folder holding a default.toml of its own (speed ratio 0.5): the FMU must read its
    own resources/default.toml, and say so."""
    slave = Slave()
    status = slave.initialize()
    return {"status": status, "speed_ratio": slave.get("speed_ratio"), "log": slave.log()}


def doctored_state(target, replacement):
    """A saved state with one number replaced: `target` is "time_step" (set to 1.5e-5 before saving),
    "rub_window" (set to 0.0375) or "time" (the state saved at t = 0.0125); its first occurrence in
    the serialized bytes becomes `replacement` (a float, or "nan", "inf"), the header resealed.
    Returns the statuses of deserializing, restoring and stepping on."""
    slave = Slave()
    slave.real("time_step", 1.5e-5)
    slave.real("rub_window", 0.0375)
    slave.initialize()
    slave.fmu.doStep(0.0, 0.0125)
    state = slave.fmu.getFMUstate()
    data = bytearray(slave.fmu.serializeFMUstate(state))
    original = {"time_step": 1.5e-5, "rub_window": 0.0375, "time": 0.0125}[target]
    pattern = struct.pack("<d", original)
    payload_at = 16 + 4 + 8 + 8
    at = data.find(pattern, payload_at)
    assert at > 0, f"{target} not found in the state"
    data[at:at + 8] = struct.pack("<d", float(replacement))
    # The header: magic (16), version (u32), payload length (u64), FNV-1a-64 checksum of the payload.
    checksum = 0xCBF29CE484222325
    for byte in data[payload_at:]:
        checksum = ((checksum ^ byte) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    data[payload_at - 8:payload_at] = struct.pack("<Q", checksum)
    outcome = {}
    restored = []
    outcome["deserialize"] = slave.status(lambda: restored.append(slave.fmu.deSerializeFMUstate(bytes(data))))
    if restored:
        outcome["restore"] = slave.status(lambda: slave.fmu.setFMUstate(restored[0]))
        outcome["step"] = slave.status(lambda: slave.fmu.doStep(0.0125, 1e-3))
    outcome["log"] = slave.log()
    return outcome


def endless_communication_step(step):
    slave = Slave()
    slave.initialize()
    status = slave.status(lambda: slave.fmu.doStep(0.0, step))
    return {"status": status, "log": slave.log()}


def rotor_file_that_is_not_a_file(path):
    slave = Slave()
    slave.fmu.setString([slave.vr["rotor_file"]], [path])
    status = slave.initialize()
    return {"status": status, "log": slave.log()}


def simulation_that_cannot_go_on(stop_time):
    """simulate_fmu with μ = 2, where no internal step finds a solution once the rub starts: the
    FMU ends the simulation with fmi2Discard and fmi2Terminated, and fmpy stops there gracefully."""
    from fmpy import simulate_fmu

    messages = []

    def logger(*args):
        messages.append(" ".join(a.decode() if isinstance(a, bytes) else str(a) for a in args[1:]))

    result = simulate_fmu(
        os.environ["FMU"],
        stop_time=stop_time,
        output_interval=1e-3,
        start_values={"friction_coefficient": 2.0},
        output=["rub_penetration", "rub_normal_force"],
        logger=logger,
    )
    return {
        "time": result["time"].tolist(),
        "penetration": result["rub_penetration"].tolist(),
        "log": "\n".join(messages),
    }


def steps_that_need_shorter_pieces(rotor_file, time_step, stop_time):
    """A rotor file whose Newton may take only `newton_max_iterations` iterations: internal steps
    that need more are retried in halves. Returns every communication step's status and the D4 orbit."""
    slave = Slave()
    slave.fmu.setString([slave.vr["rotor_file"]], [rotor_file])
    slave.real("time_step", time_step)
    slave.initialize()
    h = 1e-3
    statuses, d4 = [], []
    for k in range(int(round(stop_time / h))):
        statuses.append(slave.status(lambda: slave.fmu.doStep(k * h, h)))
        if statuses[-1] != 0:
            break
        d4.append([slave.get("D4_x"), slave.get("D4_y"), slave.get("rub_normal_force")])
    return {"statuses": statuses, "d4": d4, "log": slave.log()}


def fine_mesh(rotor_file, reduced_order_model):
    """A rotor file with a fine mesh: initialize (on the full or the reduced model), take a step; the
    statuses, the log and the process's peak memory."""
    import resource

    slave = Slave()
    slave.fmu.setString([slave.vr["rotor_file"]], [rotor_file])
    slave.fmu.setBoolean([slave.vr["reduced_order_model"]], [reduced_order_model])
    status = slave.initialize()
    step = slave.status(lambda: slave.fmu.doStep(0.0, 1e-3)) if status == 0 else None
    peak_kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return {"initialize": status, "step": step, "peak_mib": peak_kib / 1024, "log": slave.log()}


def speed_beyond_its_range(speed):
    slave = Slave()
    status = slave.status(lambda: slave.real("lpr_speed", speed))
    return {"status": status, "log": slave.log()}


if __name__ == "__main__":
    import json

    function = globals()[sys.argv[1]]
    arguments = json.loads(sys.argv[2]) if len(sys.argv) > 2 else []
    print("RESULT " + json.dumps(function(*arguments)))
