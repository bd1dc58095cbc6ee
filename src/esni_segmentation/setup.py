from glob import glob

from setuptools import find_packages, setup

package_name = 'esni_segmentation'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml', 'README.md']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ESNI maintainers',
    maintainer_email='maintainers@esni-robotics.org',
    description='Section segmentation (histogram voting, geometric rooms), boundary points, '
                'the section connectivity graph and the segmentation node.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'segmentation_node = esni_segmentation.segmentation_node:main',
        ],
    },
)
