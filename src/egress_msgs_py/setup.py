"""ament_python package egress_msgs_py (also installable with pip install -e)."""

from setuptools import find_packages, setup

PACKAGE = "egress_msgs_py"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test", "tests"]),
    package_data={PACKAGE: ["data/*"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="egress simulator team",
    maintainer_email="dev@egress-sim.invalid",
    description=("The egress contract: topics, QoS, frames and units, typed payloads on common_interfaces messages, "
                 "the parameter schema."),
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
        ],
    },
)
