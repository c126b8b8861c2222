#!/usr/bin/env python3
"""Write the free-free chain used by the scaling comparison as a torvib model file.

N inertias J = 10 kg m^2 joined by N-1 shafts k = 1e6 N m/rad with relative damping c = 10 N m s/rad
(light: the modal damping ratio is zeta_j = c*omega_j/(2k) <= 0.0032). Usage: gen_chain.py N OUT.toml
"""
import sys

J, K, C = 10.0, 1.0e6, 10.0


def chain_toml(n: int) -> str:
    out = [f'name = "free-free chain of {n} inertias (J = {J}, k = {K:.0e}, c = {C})"', ""]
    for i in range(n):
        out += ["[[inertia]]", f'name = "n{i}"', f"inertia = {J}", ""]
    for i in range(n - 1):
        out += ["[[shaft]]", f'name = "s{i}"', f'from = "n{i}"', f'to = "n{i + 1}"', f"stiffness = {K}",
                f"damping = {C}", ""]
    return "\n".join(out)


if __name__ == "__main__":
    n = int(sys.argv[1])
    with open(sys.argv[2], "w") as f:
        f.write(chain_toml(n))
