from setuptools import find_packages, setup

package_name = 'esni_eval'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['data/language/*']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml', 'README.md']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ESNI maintainers',
    maintainer_email='maintainers@esni-robotics.org',
    description='Evaluation and the experiments of the paper: the only package that combines '
                'the simulator with the explorer, segmentation, navigator and commander.',
    license='Apache-2.0',
    tests_require=['pytest'],
)
