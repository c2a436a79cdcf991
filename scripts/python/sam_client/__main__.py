from sam_client.random_episode import main

main()
