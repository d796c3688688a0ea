"""Running the command line inside a test."""

from stabnoise.cli.main import main


def run(argv, capsys):
    """Run ``stabnoise ARGV``; return (exit status, stdout, stderr), status 0 when it returns normally."""
    try:
        main(argv)
        code = 0
    except SystemExit as stop:
        code = stop.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err
