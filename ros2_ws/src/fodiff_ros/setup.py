from setuptools import setup

package_name = "fodiff_ros"

setup(
    name=package_name,
    version="0.1.0",
    packages=[package_name],
    package_data={package_name: ["fastdds_profile.xml"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="fodiff developers",
    maintainer_email="dev@fodiff.invalid",
    description="ROS glue shared by the fodiff nodes",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [],
    },
)
