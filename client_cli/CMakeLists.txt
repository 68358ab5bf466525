# placeholder, replaced by the client CLI
