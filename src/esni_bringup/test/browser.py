"""Debian's chromium, headless, driven by selenium through Debian's chromedriver, for tests."""

import pathlib
import shutil
import tempfile
from typing import Optional

from selenium import webdriver
from selenium.webdriver.chrome.service import Service

REPO = pathlib.Path(__file__).resolve().parents[3]
AXE = REPO / 'tools' / 'js' / 'node_modules' / 'axe-core' / 'axe.min.js'
OUT = REPO / 'out' / 'web'

# As root, with no network: no sandbox, and none of chromium's calls home (each refused).
FLAGS = ('--headless=new', '--no-sandbox', '--disable-gpu', '--disable-quic',
         '--no-first-run', '--disable-background-networking', '--disable-component-update',
         '--disable-sync', '--disable-dev-shm-usage', '--mute-audio')


def chromium(width: int = 1280, height: int = 900,
             fake_audio: Optional[pathlib.Path] = None) -> webdriver.Chrome:
    """
    Start a headless chromium; the caller quits it.

    :param fake_audio: a WAV file the page's microphone plays (looping), with permission
        granted; None: the fake device's beep, also granted.
    :raises AssertionError: naming what to install when chromium or chromedriver is missing.
    """
    browser = shutil.which('chromium')
    driver = shutil.which('chromedriver')
    assert browser and driver, ('the browser tests need the Debian packages chromium and '
                                'chromium-driver: ./esni test installs them (apt-get install '
                                'chromium chromium-driver)')
    options = webdriver.ChromeOptions()
    options.binary_location = browser
    for flag in FLAGS:
        options.add_argument(flag)
    options.add_argument(f'--window-size={width},{height}')
    options.add_argument(f'--user-data-dir={tempfile.mkdtemp(prefix="esni-chromium-")}')
    options.add_argument('--use-fake-ui-for-media-stream')
    options.add_argument('--use-fake-device-for-media-stream')
    if fake_audio is not None:
        options.add_argument(f'--use-file-for-fake-audio-capture={fake_audio}')
    return webdriver.Chrome(service=Service(executable_path=driver), options=options)


def axe_violations(driver: webdriver.Chrome) -> list[dict]:
    """Run axe-core on the page; return its violations (id, impact, help, nodes)."""
    assert AXE.exists(), f'{AXE} is missing: ./esni test installs it (npm ci --prefix tools/js)'
    driver.execute_script(AXE.read_text())
    result = driver.execute_async_script(
        'const done = arguments[arguments.length - 1];'
        'axe.run(document).then((r) => done(r.violations.map((v) => ({id: v.id, '
        'impact: v.impact, help: v.help, nodes: v.nodes.map((n) => n.html)}))));')
    return result
