"""The flow node with the hull's added-mass correction off: an unstable coupling on purpose (tests only).

The rigid-body core is handed the added mass the flow measures (and the node reports it in its step
statistics) but integrates M u̇ = Q without it, the flow's reaction to the hull's last acceleration
inside Q: the explicit partitioned coupling. A hull lighter than its added mass (the Table 1 hull's
heave added mass afloat in the plane is about 2.4 times its mass) then diverges, its flow force
flipping sign and growing by m_a/m every step (Causin, Gerbeau & Nobile 2005).
``python -m uncorrected_flow_node`` runs it as ``python -m egress_flow.node`` runs the real one.
"""

from __future__ import annotations

from egress_flow import node


class UncorrectedBodies(node.VehicleBodies):
    """The flow node's bodies, integrating the flow's loads without the implicit added-mass correction."""

    def step(self, h, loads=None):
        loads.hull_added_mass = None
        super().step(h, loads)


if __name__ == "__main__":
    node.VehicleBodies = UncorrectedBodies
    raise SystemExit(node.main())
