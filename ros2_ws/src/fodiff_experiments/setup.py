from setuptools import find_packages, setup

package_name = "fodiff_experiments"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["py.typed"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools", "numpy", "scipy", "matplotlib", "dask", "distributed", "tqdm"],
    zip_safe=True,
    maintainer="fodiff developers",
    maintainer_email="dev@fodiff.invalid",
    description="fodiff experiments: sweeps on Dask, tuning, robustness, the paper's results",
    license="Apache-2.0",
    entry_points={"console_scripts": []},
)
