from osdag.cli.app import main

main()
