"""ament_python package egress_flow (also installable with pip install -e)."""

from setuptools import find_packages, setup

PACKAGE = "egress_flow"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test", "tests"]),
    package_data={PACKAGE: ["data/*", "validation/data/*"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="egress simulator team",
    maintainer_email="dev@egress-sim.invalid",
    description="Flow/6DOF node: rigid-body core for hull and wheels, two-phase VOF flow, actuator-disc propellers.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "flow_node=egress_flow.node:main",
        ],
    },
)
