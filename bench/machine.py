"""The machine a benchmark ran on, for the tables of bench/run.sh and bench/peers/run.sh."""
import platform


def cpu_model():
    """model name, with family/model/stepping (the hypervisor may hide the full name)."""
    info = {}
    with open("/proc/cpuinfo") as f:
        for line in f:
            if ":" in line:
                k, v = line.split(":", 1)
                info.setdefault(k.strip(), v.strip())
            elif not line.strip() and info:
                break
    name = info.get("model name", platform.processor() or "unknown")
    extra = [f"family {info[k2]}" if k2 == "cpu family" else f"{k2} {info[k2]}"
             for k2 in ("cpu family", "model", "stepping") if k2 in info]
    virt = " under a hypervisor" if "hypervisor" in info.get("flags", "").split() else ""
    return f"{name} ({', '.join(extra)}){virt}"
