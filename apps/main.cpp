// placeholder: the CLI is being written (see apps/).
int main() { return 0; }
