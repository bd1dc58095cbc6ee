from glob import glob

from setuptools import find_packages, setup

package_name = 'esni_core'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['data/*.yaml', 'data/homes/*', 'data/homes/real/*']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml', 'README.md']),
        # Files only: a glob of data/homes/* would include the real/ folder itself.
        ('share/' + package_name + '/homes', glob('esni_core/data/homes/*.yaml')),
        ('share/' + package_name + '/homes/real', glob('esni_core/data/homes/real/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ESNI maintainers',
    maintainer_email='maintainers@esni-robotics.org',
    description='ESNI shared pure-Python core: homes, knowledge base, grid geometry.',
    license='Apache-2.0',
    tests_require=['pytest'],
)
