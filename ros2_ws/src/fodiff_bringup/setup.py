from glob import glob

from setuptools import setup

package_name = "fodiff_bringup"

setup(
    name=package_name,
    version="0.1.0",
    packages=[package_name],
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="fodiff developers",
    maintainer_email="dev@fodiff.invalid",
    description="fodiff system bring-up",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "system = fodiff_bringup.system:main",
            "echo = fodiff_bringup.echo:main",
            "replay = fodiff_bringup.replay:main",
            "report = fodiff_bringup.report:main",
        ],
    },
)
