from glob import glob

from setuptools import find_packages, setup

package_name = 'esni_language'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['data/*.yaml', 'data/*.dict']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml', 'README.md']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ESNI maintainers',
    maintainer_email='maintainers@esni-robotics.org',
    description='Commands to contextual queries and task plans (NLTK); parser and speech nodes.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'parser_node = esni_language.parser_node:main',
            'speech_node = esni_language.speech_node:main',
        ],
    },
)
