"""Debian's headless Chromium under Selenium, for the studio's page tests (nothing is downloaded)."""
from selenium import webdriver
from selenium.webdriver.chrome.service import Service


def browser(profile):
    o = webdriver.ChromeOptions()
    o.binary_location = "/usr/bin/chromium"
    for a in ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
              "--disable-background-networking", "--disable-component-update", "--disable-sync",
              "--disable-dev-shm-usage", f"--user-data-dir={profile}", "--window-size=1400,1000"]:
        o.add_argument(a)
    o.set_capability("goog:loggingPrefs", {"browser": "ALL"})  # script errors, for script_errors()
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)


def script_errors(d):
    """The page's script errors so far: the console's SEVERE lines, less the failed requests an
    error answer (a 4xx the page shows) leaves there."""
    return [e["message"] for e in d.get_log("browser")
            if e["level"] == "SEVERE" and "Failed to load resource" not in e["message"]]
